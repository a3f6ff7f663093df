//! The tyre contact-patch filter.
//!
//! A wheel with a uniform contact patch of length `a` [m] sees the road averaged over
//! `[x − a/2, x + a/2]`, and spreads its force uniformly over the same patch. Both are the same
//! convolution with the box kernel `1/a · 1{|ξ| ≤ a/2}` (the kernel is even, so "what the wheel
//! sees" and "where its force goes" are one operator), and on the periodic ring a convolution is
//! exact as a multiplication of the Fourier coefficients: bin `m` is multiplied by
//!
//! `sinc(k a/2) = sin(k a/2)/(k a/2)`,  `k = 2π m'/L` [rad/m],
//!
//! with `m'` the signed frequency (`m' = m` for `m ≤ N/2`, `m − N` above) and `L = N·Δx`. The
//! factor is even in `k`, so real samples stay real.
//!
//! **Nyquist bin** (`N` even, `m = N/2`): the sample pattern `(−1)^i` is taken as the cosine
//! `cos(π x/Δx)` (the band-limited reading; a sine at that wavenumber vanishes at every sample), so
//! it is multiplied by `sinc(π a/(2Δx))`, the exact patch average of that cosine. This is the
//! same wavenumber `π/Δx` that `washboard-spectrum`'s `wavenumbers` reports for bin `N/2`.
//!
//! Used for both (filter the samples before building the wheel's spline, filter the cell-mean
//! loads before the deformation law), a road harmonic of wavenumber `k` passes the patch twice per
//! passage: the linear per-pass factor becomes `1 + p̂·Ĝ(k)·sinc²(k a/2)`.
//!
//! `a = 0` is the paper's point contact: [`ContactPatch::apply`] is then the identity, exactly (no
//! FFT is planned or run).
//!
//! ## References
//! - R. N. Bracewell, *The Fourier Transform and Its Applications*, 3rd ed., ch. 4 (the
//!   rectangle function and its transform `sinc`).

use crate::RoadError;
use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::TAU;
use std::sync::Arc;

/// The contact-patch filter of length `a` [m] on a ring of `N` samples at spacing `Δx` [m],
/// planned once (FFT plans and the per-bin factors).
#[derive(Clone)]
pub struct ContactPatch {
    n_samples: usize,
    spacing: f64,
    length: f64,
    plan: Option<Plan>,
}

#[derive(Clone)]
struct Plan {
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    /// sinc(k_m a/2)/N per bin (the 1/N of the inverse FFT folded in).
    factors: Vec<f64>,
    scratch_len: usize,
}

impl std::fmt::Debug for ContactPatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ContactPatch")
            .field("n_samples", &self.n_samples)
            .field("spacing", &self.spacing)
            .field("length", &self.length)
            .finish_non_exhaustive()
    }
}

/// The uniform contact patch's factor `sinc(k a/2) = sin(k a/2)/(k a/2)` [-] on a mode of
/// wavenumber `k` [rad/m] through a patch of length `a` [m] (1 for point contact, `a = 0`): what
/// the wheel sees of the mode, and the mean of a load spread over the patch. The one definition
/// of the workspace ([`ContactPatch::transfer`], the linear theory and the studies call it).
pub fn contact_patch_factor(wavenumber: f64, contact_length: f64) -> f64 {
    sinc(0.5 * wavenumber * contact_length)
}

/// `sin z / z`, with its Taylor series near 0 (relative error < 1e-16 for |z| < 1e-3).
pub fn sinc(z: f64) -> f64 {
    if z.abs() < 1e-3 {
        let z2 = z * z;
        1.0 - z2 / 6.0 * (1.0 - z2 / 20.0)
    } else {
        z.sin() / z
    }
}

impl ContactPatch {
    /// Plans the filter for `n_samples` samples at `spacing` Δx [m] with patch length `length`
    /// a [m] (`a = 0`: point contact, the identity).
    ///
    /// Errors: `n_samples == 0`, a spacing that is not positive and finite, a length that is
    /// negative or not finite.
    pub fn new(n_samples: usize, spacing: f64, length: f64) -> Result<Self, RoadError> {
        if n_samples == 0 {
            return Err(RoadError::TooFewSamples {
                what: "contact patch",
                min: 1,
                got: 0,
            });
        }
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(RoadError::InvalidParameter {
                name: "spacing",
                value: spacing,
                reason: "must be positive and finite",
            });
        }
        if !(length.is_finite() && length >= 0.0) {
            return Err(RoadError::InvalidParameter {
                name: "contact_length",
                value: length,
                reason: "must be non-negative and finite",
            });
        }
        let plan = (length > 0.0).then(|| {
            let mut planner = FftPlanner::new();
            let forward = planner.plan_fft_forward(n_samples);
            let inverse = planner.plan_fft_inverse(n_samples);
            let scratch_len = forward
                .get_inplace_scratch_len()
                .max(inverse.get_inplace_scratch_len());
            let ring = n_samples as f64 * spacing;
            let inv_n = 1.0 / n_samples as f64;
            let factors = (0..n_samples)
                .map(|m| {
                    let signed = signed_frequency(m, n_samples);
                    let k = TAU * signed as f64 / ring;
                    sinc(0.5 * k * length) * inv_n
                })
                .collect();
            Plan {
                forward,
                inverse,
                factors,
                scratch_len,
            }
        });
        Ok(Self {
            n_samples,
            spacing,
            length,
            plan,
        })
    }

    /// Patch length a [m].
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Number of samples N the filter is planned for.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }

    /// Sample spacing Δx [m].
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// `true` for the point contact (a = 0), where [`ContactPatch::apply`] changes nothing.
    pub fn is_identity(&self) -> bool {
        self.plan.is_none()
    }

    /// The filter's factor `sinc(k a/2)` [-] at wavenumber `k` [rad/m] (1 for a = 0).
    pub fn transfer(&self, k: f64) -> f64 {
        contact_patch_factor(k, self.length)
    }

    /// Replaces `samples` (road elevations [m] or loads [N] at the ring's samples) by their patch
    /// average. Allocates one complex buffer of N plus FFT scratch per call (see
    /// [`ContactPatch::apply_with`] for the allocation-free form).
    ///
    /// Errors: `samples.len() != N`.
    pub fn apply(&self, samples: &mut [f64]) -> Result<(), RoadError> {
        self.apply_with(samples, &mut PatchWork::default())
    }

    /// [`ContactPatch::apply`] with the complex buffer and the FFT scratch kept in `work`
    /// (sized on the first call, reused after: no allocation per call). The result is the same,
    /// bit for bit.
    ///
    /// Errors: `samples.len() != N`.
    pub fn apply_with(&self, samples: &mut [f64], work: &mut PatchWork) -> Result<(), RoadError> {
        if samples.len() != self.n_samples {
            return Err(RoadError::LengthMismatch {
                what: "contact patch samples",
                expected: self.n_samples,
                got: samples.len(),
            });
        }
        let Some(plan) = &self.plan else {
            return Ok(());
        };
        let (buffer, scratch) = (&mut work.buffer, &mut work.scratch);
        buffer.clear();
        buffer.extend(samples.iter().map(|&u| Complex64::new(u, 0.0)));
        scratch.clear();
        scratch.resize(plan.scratch_len, Complex64::new(0.0, 0.0));
        plan.forward.process_with_scratch(buffer, scratch);
        for (z, f) in buffer.iter_mut().zip(&plan.factors) {
            *z *= *f;
        }
        plan.inverse.process_with_scratch(buffer, scratch);
        for (u, z) in samples.iter_mut().zip(buffer.iter()) {
            *u = z.re;
        }
        Ok(())
    }
}

/// The buffers of [`ContactPatch::apply_with`]: one complex buffer of N and the FFT scratch,
/// empty until the first call.
#[derive(Debug, Clone, Default)]
pub struct PatchWork {
    buffer: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

/// Signed frequency of FFT bin `m` of `n`: `m` for `m ≤ n/2`, `m − n` above (the Nyquist bin of
/// an even `n` counts as `+n/2`; the filter factor is even, so the sign does not matter there).
fn signed_frequency(m: usize, n: usize) -> i64 {
    if m <= n / 2 {
        m as i64
    } else {
        m as i64 - n as i64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sinc_series_matches_the_quotient_where_both_are_accurate() {
        // at z = 1e-3 the quotient is accurate to ~1e-13 (cancellation-free sin), the series to 1e-19
        let z = 1e-3;
        assert!((sinc(z * 0.999_999) - z.sin() / z).abs() <= 1e-12);
        assert_eq!(sinc(0.0), 1.0);
    }

    #[test]
    fn signed_frequencies() {
        assert_eq!(signed_frequency(0, 8), 0);
        assert_eq!(signed_frequency(4, 8), 4);
        assert_eq!(signed_frequency(5, 8), -3);
        assert_eq!(signed_frequency(3, 7), 3);
        assert_eq!(signed_frequency(4, 7), -3);
    }
}
