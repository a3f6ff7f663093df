//! The `stability` study: the linear per-pass growth factor |g| of each scanned mode of a flat
//! road at each scanned speed ([`washboard_plan::pass_theory`]: deposition, transport,
//! relaxation and the contact filters), the largest over the modes at each speed, and the
//! **critical speed**: the lowest speed of the scan above which some mode grows.
//!
//! The critical speed is found on the grid and refined by bisection between the last grid
//! speed where no mode grows and the next, on `F(v) = max_k |g(v, k)|` over the same modes,
//! until the bracket is below [`CRITICAL_SPEED_RTOL`] of the speed (F is continuous in v, so the
//! bisection keeps a sign change). It is the speed where the first mode reaches |g| = 1; its
//! wavelength is that mode's and its frequency `f* = v_c/λ_c` [Hz]. It is `None` where no
//! scanned speed grows, and also where the slowest scanned speed already grows
//! ([`Critical::BelowScan`]: the onset lies below `study.speed.from`).
//!
//! Each speed is an independent pure function of the plan (rayon over speeds), so the result is
//! bit-identical at any thread count. A point where a gain does not exist (an undamped car at
//! resonance) holds NaN and is counted.

use crate::Execution;
use rayon::prelude::*;
use washboard_plan::stability::StabilityPlan;

/// The relative bracket [-] to which the critical speed is refined (the 1e-6 with room:
/// each bisection step costs one evaluation of every mode).
pub const CRITICAL_SPEED_RTOL: f64 = 1e-10;

/// The onset of growth over the scanned speeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Critical {
    /// Growth begins inside the scan.
    At {
        /// The critical speed v_c [m/s].
        speed: f64,
        /// The wavelength of the first mode to grow λ_c [m].
        wavelength: f64,
        /// `v_c/λ_c` [Hz]: the frequency at which that mode passes under the wheel.
        frequency: f64,
    },
    /// Some mode grows at every speed from the slowest scanned one: the onset lies below it.
    BelowScan,
    /// No scanned speed grows.
    NoGrowth,
}

/// The `stability` study's result.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityResult {
    /// The scanned speeds [m/s].
    pub speeds: Vec<f64>,
    /// The scanned wavelengths [m], increasing.
    pub wavelengths: Vec<f64>,
    /// |g| [-] per point, one row per wavelength (`growth[iw·n_speeds + iv]`).
    pub growth: Vec<f64>,
    /// The largest |g| [-] over the modes at each speed.
    pub max_growth: Vec<f64>,
    /// The wavelength [m] of that largest |g| at each speed.
    pub wavelength_at_max: Vec<f64>,
    /// The onset of growth.
    pub critical: Critical,
    /// Points where a gain does not exist (NaN in `growth`).
    pub singular: usize,
    /// True when the wavelengths are the ring's modes L/j.
    pub ring_modes: bool,
    /// What the plan's assumptions dropped from the scenario (see the plan).
    pub plan_warnings: Vec<String>,
}

/// The largest |g| over the plan's modes at `speed` [m/s], with its mode's index (the first of
/// equal values; NaN points are skipped), and every |g| in mode order.
fn modes_at(plan: &StabilityPlan, speed: f64) -> (Vec<f64>, Option<usize>) {
    let theory = plan.theory(speed);
    let values: Vec<f64> = plan
        .wavelengths
        .iter()
        .map(|w| theory.growth(std::f64::consts::TAU / w).unwrap_or(f64::NAN))
        .collect();
    let mut best: Option<usize> = None;
    for (i, &g) in values.iter().enumerate() {
        if !g.is_nan() && best.is_none_or(|b| g > values[b]) {
            best = Some(i);
        }
    }
    (values, best)
}

fn max_at(plan: &StabilityPlan, speed: f64) -> (f64, Option<usize>) {
    let (values, best) = modes_at(plan, speed);
    (best.map_or(f64::NAN, |b| values[b]), best)
}

/// Computes the study (see the module docs).
pub fn compute(plan: &StabilityPlan, execution: Execution) -> StabilityResult {
    let columns: Vec<(Vec<f64>, Option<usize>)> = match execution {
        Execution::Serial => plan.speeds.iter().map(|&v| modes_at(plan, v)).collect(),
        Execution::Parallel => plan.speeds.par_iter().map(|&v| modes_at(plan, v)).collect(),
    };
    let (nv, nw) = (plan.speeds.len(), plan.wavelengths.len());
    let mut growth = vec![f64::NAN; nv * nw];
    for (iv, (values, _)) in columns.iter().enumerate() {
        for (iw, g) in values.iter().enumerate() {
            growth[iw * nv + iv] = *g;
        }
    }
    let max_growth: Vec<f64> = columns
        .iter()
        .map(|(values, best)| best.map_or(f64::NAN, |b| values[b]))
        .collect();
    let wavelength_at_max = columns
        .iter()
        .map(|(_, best)| best.map_or(f64::NAN, |b| plan.wavelengths[b]))
        .collect();
    let critical = critical_speed(plan, &max_growth);
    StabilityResult {
        speeds: plan.speeds.clone(),
        wavelengths: plan.wavelengths.clone(),
        singular: growth.iter().filter(|g| g.is_nan()).count(),
        growth,
        max_growth,
        wavelength_at_max,
        critical,
        ring_modes: plan.ring_modes,
        plan_warnings: plan.warnings.clone(),
    }
}

/// The onset on the grid `max_growth` (per speed of the plan), refined by bisection.
fn critical_speed(plan: &StabilityPlan, max_growth: &[f64]) -> Critical {
    let grows = |g: f64| g > 1.0;
    let Some(&last) = max_growth.last() else {
        return Critical::NoGrowth;
    };
    if !grows(last) {
        return Critical::NoGrowth;
    }
    // The first grid speed from which every faster one grows.
    let first = max_growth
        .iter()
        .rposition(|&g| !grows(g))
        .map_or(0, |i| i + 1);
    if first == 0 {
        return Critical::BelowScan;
    }
    let (mut lo, mut hi) = (plan.speeds[first - 1], plan.speeds[first]);
    while hi - lo > CRITICAL_SPEED_RTOL * hi {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if grows(max_at(plan, mid).0) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let speed = 0.5 * (lo + hi);
    // The mode that grows first: the largest at the upper end of the bracket (it grows there).
    let wavelength = max_at(plan, hi).1.map_or(f64::NAN, |b| plan.wavelengths[b]);
    Critical::At {
        speed,
        wavelength,
        frequency: speed / wavelength,
    }
}
