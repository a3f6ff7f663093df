//! The slope limit (avalanche): no slope between periodic neighbours steeper than the angle of
//! repose, reached by mass-conserving transfers.
//!
//! **Problem.** Given road samples `u_i` [m] at spacing Δx [m] on the ring and the limit
//! `tan_max` [-], make `|u_{i+1} − u_i| ≤ h = Δx·tan_max` for every periodic pair
//! `(i, i+1 mod n)`, moving material only between neighbours, so the sum (the mean) is kept.
//!
//! **Algorithm** (Gauss–Seidel avalanche). Sweep the pairs, alternately forward (`i = 0..n`) and
//! backward (`i = n−1..=0`, so that a move's effect reaches both neighbours within two sweeps).
//! A pair whose drop `|d| = |u_{i+1} − u_i|` exceeds `h + tol` is brought exactly to the limit by
//! moving `e = (|d| − h)/2` from the higher to the lower sample, `a ← a − e`, `b ← b + e`: a
//! pairwise transfer, which conserves `a + b` up to the rounding of the two additions (one ulp
//! each), hence the sum to round-off. Stop after the first sweep without a move.
//!
//! **Tolerance.** `tol = max(10⁻¹² h, 4 ε_mach max_i |u_i|)`: the first term is the requested
//! `+1e-12` relative to `h`; the second covers the rounding of `a − e` and `b + e` (an ulp of
//! each sample), without which a pair rounded just above `h + tol` could be "corrected" forever
//! by moves too small to change a sample. For roads with `max|u| ≤ 10⁻¹² h/(4 ε_mach) ≈ 1100 h`
//! (any road whose mean is near zero) the first term is the larger, so every final drop is at
//! most `h (1 + 10⁻¹²)`.
//!
//! **Termination.** With `ε = |d| − h > tol`, the move changes `Σ u_i²` by
//! `(a − e)² + (b + e)² − a² − b² = −ε h − ε²/2 < −tol·h`, while the mean is fixed, so
//! `V = Σ (u_i − ū)² ≥ 0` falls by more than `tol·h` per move: at most `V₀/(tol·h)` moves, a
//! finite number (in exact arithmetic). Each move also keeps both values between the old ones
//! (`b < b + e < a − e < a`), so `max|u|` never grows. As a safeguard against floating-point
//! stalls and for a bounded run time, [`limit_slope_with`] stops with
//! [`RoadError::NoConvergence`] after `max_sweeps` sweeps; the samples then hold the partly
//! limited road (mean kept, `V` lowered by every move made).
//!
//! **No-op.** A road already within the limit sees one read-only sweep: no sample is written,
//! so it stays bit-identical.
//!
//! **Convergence in practice.** Isolated spikes and steps a few `h` high settle in a few sweeps;
//! the number of sweeps grows with the width (in samples) of the region the avalanche must
//! reshape, roughly as its square for the geometric tail, so a road far steeper than the limit
//! over long stretches needs many sweeps (see [`DEFAULT_MAX_SWEEPS`]).

use crate::RoadError;

/// The sweep bound of [`limit_slope`]: 100 000 sweeps (≈ 2·10⁹ pair checks on a 16 384-sample
/// ring, seconds), far beyond what a road near its limit needs.
pub const DEFAULT_MAX_SWEEPS: usize = 100_000;

/// What one slope-limit call did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SlopeLimitReport {
    /// Sweeps over all pairs, including the final one without a move (1 for a road already
    /// within the limit).
    pub sweeps: usize,
    /// Pairwise transfers made (0: the road was not written).
    pub moves: usize,
}

/// Limits every periodic slope of `samples` (road elevations [m] at spacing `spacing` Δx [m]) to
/// `tan_max` [-] by mass-conserving pairwise transfers (see the module documentation), with at
/// most [`DEFAULT_MAX_SWEEPS`] sweeps.
///
/// Errors: as [`limit_slope_with`].
pub fn limit_slope(
    samples: &mut [f64],
    spacing: f64,
    tan_max: f64,
) -> Result<SlopeLimitReport, RoadError> {
    limit_slope_with(samples, spacing, tan_max, DEFAULT_MAX_SWEEPS)
}

/// [`limit_slope`] with the sweep bound `max_sweeps` (≥ 1).
///
/// Errors (samples unchanged): no samples, a spacing or `tan_max` that is not positive and
/// finite, a limit drop `Δx·tan_max` that is not positive and finite, `max_sweeps == 0`, or a
/// non-finite sample. [`RoadError::NoConvergence`] after `max_sweeps` sweeps with moves (samples
/// partly limited).
pub fn limit_slope_with(
    samples: &mut [f64],
    spacing: f64,
    tan_max: f64,
    max_sweeps: usize,
) -> Result<SlopeLimitReport, RoadError> {
    let drop = check_inputs(samples, spacing, tan_max, max_sweeps)?;
    let largest = samples.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let tolerance = (1e-12 * drop).max(4.0 * f64::EPSILON * largest);
    let threshold = drop + tolerance;
    let mut moves = 0;
    for sweep in 0..max_sweeps {
        let made = if sweep % 2 == 0 {
            sweep_pairs(samples, 0..samples.len(), drop, threshold)
        } else {
            sweep_pairs(samples, (0..samples.len()).rev(), drop, threshold)
        };
        moves += made;
        if made == 0 {
            return Ok(SlopeLimitReport {
                sweeps: sweep + 1,
                moves,
            });
        }
    }
    Err(RoadError::NoConvergence {
        what: "slope limit",
        limit: max_sweeps,
    })
}

/// The largest periodic drop `max_i |u_{i+1} − u_i|` [m] of `samples` (0 for fewer than two).
pub fn max_drop(samples: &[f64]) -> f64 {
    let n = samples.len();
    (0..n).fold(0.0, |m, i| m.max((samples[(i + 1) % n] - samples[i]).abs()))
}

/// One sweep over the pairs `(i, i+1 mod n)` in the order `order`; returns the moves made.
fn sweep_pairs(
    samples: &mut [f64],
    order: impl Iterator<Item = usize>,
    drop: f64,
    threshold: f64,
) -> usize {
    let n = samples.len();
    let mut moves = 0;
    for i in order {
        let j = if i + 1 == n { 0 } else { i + 1 };
        let d = samples[j] - samples[i];
        if d.abs() > threshold {
            let e = 0.5 * (d.abs() - drop);
            let (high, low) = if d > 0.0 { (j, i) } else { (i, j) };
            samples[high] -= e;
            samples[low] += e;
            moves += 1;
        }
    }
    moves
}

/// Validates the inputs and returns the limit drop `h = Δx·tan_max` [m].
fn check_inputs(
    samples: &[f64],
    spacing: f64,
    tan_max: f64,
    max_sweeps: usize,
) -> Result<f64, RoadError> {
    if samples.is_empty() {
        return Err(RoadError::TooFewSamples {
            what: "slope limit",
            min: 1,
            got: 0,
        });
    }
    for (name, value) in [("spacing", spacing), ("tan_max", tan_max)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(RoadError::InvalidParameter {
                name,
                value,
                reason: "must be positive and finite",
            });
        }
    }
    let drop = spacing * tan_max;
    if !(drop.is_finite() && drop > 0.0) {
        return Err(RoadError::InvalidParameter {
            name: "tan_max",
            value: tan_max,
            reason: "times the spacing must be positive and finite",
        });
    }
    if max_sweeps == 0 {
        return Err(RoadError::InvalidParameter {
            name: "max_sweeps",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    if let Some((index, &value)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(RoadError::NonFinite {
            what: "sample",
            index,
            value,
        });
    }
    Ok(drop)
}
