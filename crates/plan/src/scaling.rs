//! The error of pass scaling (`study.passes_per_vehicle` M) and when it is warned about.
//!
//! **Derivation.** Under the linear law a linear vehicle multiplies every road mode of
//! wavenumber k by `g = 1 + z` per passage, `z = p·G(k)·T(k)` (passage gain G, per-pass
//! transfer T of [`crate::pass_theory`]; V = |g|). One scaled step holds the loads fixed over its M passes, so it multiplies the mode
//! by `h = 1 + M z` instead of `g^M`: it is the forward-Euler step of size M of the pass-by-pass
//! evolution. With `ln h − M ln g = −M(M−1) z²/2 + O(M³ z³)`, the relative error of one step is
//! `≈ M(M−1)|z|²/2`, and the logarithmic errors of K steps add: `E ≈ K·M(M−1)|z|²/2`. Equal to
//! 0 for M = 1; it grows as the square of `M|z|`, so `M·|g − 1| ≪ 1` is the condition for
//! scaling to be accurate. With a decay the per-pass z shrinks by `n^(b−1) ≤ 1`, so the bound
//! with the first pass's z is conservative. A fleet's steps are each one class's: their
//! logarithmic errors add, class c's in a share s_c of the steps, so `E ≈ K·M(M−1)/2·
//! max_k Σ_c s_c|z_c(k)|²` (all classes at their reference speeds).
//!
//! **Assumptions, checked or stated where they are used:** the linear law (the power law has
//! no linear growth factor: the estimate is not made and a warning says so); the vehicle's
//! linear part (bilinear, friction, cubic terms dropped) for its gain; every resolved wavenumber
//! of the ring (bins 1..=N/2) may be present in the road, so the largest |z| over them is used.
//! The run is warned when `E` exceeds [`SCALING_ERROR_WARNING`]; the base wavenumber's own `E`
//! is reported beside it (on `fig7-bilinear` at M = 2, 5, 10, 20 over 100 represented passes it
//! is 1.30e-2, 5.19e-2, 0.117, 0.247 where the base's measured error against M = 1 is 1.09e-2,
//! 4.18e-2, 8.80e-2, 0.165; the maximum over all wavenumbers is ten times larger there).

use crate::TheoryError;
use crate::pass_theory::PassTheory;
use washboard_scenario::{DeformationSpec, Scenario};

/// The relative cascade error `E` above which pass scaling is warned about [-]: a per-mille
/// error in the amplitudes, the size of a visible difference in a cascade plot and well above
/// the solver tolerances.
pub const SCALING_ERROR_WARNING: f64 = 1e-3;

/// The estimated error of pass scaling over a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScalingError {
    /// Represented passes per simulated passage M.
    pub passes_per_vehicle: usize,
    /// The largest `|z| = |g − 1|` [-] over the ring's resolved wavenumbers (a fleet's
    /// share-weighted root mean square `(Σ_c s_c|z_c|²)^½`).
    pub max_change: f64,
    /// The wavelength [m] where it lies.
    pub wavelength: f64,
    /// The relative error of one scaled step, `M(M−1)|z|²/2` [-].
    pub per_step: f64,
    /// The relative error over the run's K simulated passages, `K·M(M−1)|z|²/2` [-].
    pub total: f64,
    /// `|z|` at the base wavenumber [-] (the cascade's first harmonic).
    pub base_change: f64,
    /// The relative error of the base over the run, `K·M(M−1)|z_base|²/2` [-].
    pub base_total: f64,
}

/// The estimate for `vehicles` K simulated passages of M represented ones each, from the linear
/// theory of a pass `theory` ([`crate::pass_theory`]: one vehicle, or every class of a fleet
/// with its share), or why it cannot be made (the power law, no linear part, a gain that does
/// not exist).
///
/// A fleet's steps carry each class's error as often as its share: the per-step error is
/// `M(M−1)/2·Σ_c s_c|z_c(k)|²` ([`PassTheory::mean_square_change`]), maximised over the ring's
/// wavenumbers; `max_change` and `base_change` report its root, `(Σ_c s_c|z_c|²)^½` (`|z|` for
/// one vehicle).
pub fn estimate(
    s: &Scenario,
    theory: Result<&PassTheory<'_>, &TheoryError>,
    vehicles: usize,
    passes_per_vehicle: usize,
) -> Result<ScalingError, TheoryError> {
    let DeformationSpec::Linear { .. } = s.deformation else {
        return Err(TheoryError::PowerLaw);
    };
    let theory = theory.map_err(Clone::clone)?;
    let rms = theory
        .max_over_ring(s.road.samples(), s.road.wavenumber(), |t, k| {
            t.rms_change(k)
        })
        .map_err(|e| TheoryError::PassageGain(Box::new(e)))?;
    let m = passes_per_vehicle as f64;
    let per_step = |z: f64| m * (m - 1.0) * z * z / 2.0;
    Ok(ScalingError {
        passes_per_vehicle,
        max_change: rms.max,
        wavelength: std::f64::consts::TAU / rms.wavenumber,
        per_step: per_step(rms.max),
        total: vehicles as f64 * per_step(rms.max),
        base_change: rms.base,
        base_total: vehicles as f64 * per_step(rms.base),
    })
}

/// The warning for a run with pass scaling, if it needs one: an estimate above
/// [`SCALING_ERROR_WARNING`], or no estimate at all.
pub fn warning(estimate: &Result<ScalingError, TheoryError>) -> Option<String> {
    match estimate {
        Ok(e) if e.passes_per_vehicle > 1 && e.total > SCALING_ERROR_WARNING => Some(format!(
            "study.passes_per_vehicle = {}: each simulated passage stands for {} with its loads held fixed; the largest per-pass change |g - 1| = {:.3e} (wavelength {:.6} m) gives an estimated relative cascade error K·M(M-1)|g-1|²/2 = {:.3e} > {SCALING_ERROR_WARNING:e} ({:.3e} at the base wavelength): lower passes_per_vehicle",
            e.passes_per_vehicle,
            e.passes_per_vehicle,
            e.max_change,
            e.wavelength,
            e.total,
            e.base_total
        )),
        Ok(_) => None,
        Err(why) => Some(format!(
            "study.passes_per_vehicle > 1: the pass-scaling error is not estimated ({why})"
        )),
    }
}
