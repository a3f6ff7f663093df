//! Relaxation (diffusion) of the road, exact per ring mode, and the transport law's derivative
//! in the same FFT round trip.
//!
//! **Relaxation.** Over an interval the road diffuses with diffusivity `D` [m²] (`D = D_t·Δt`
//! for a rate `D_t` [m²/s] over `Δt` [s], or a per-pass value): each ring mode is multiplied by
//! the exact heat-kernel factor
//!
//! `û_k ← exp(−D k²) · û_k`,  `k = 2πj/L` [rad/m] (see [`relaxation_factor`]),
//!
//! the signed wavenumber of mode `j` (`j` and `j − n` identified, `L = n·Δx`; see
//! [`mode_wavenumber`]). There is no step-size limit (the factor is exact for any `D ≥ 0`), the
//! mean (`k = 0`) is untouched, and `D = 0` returns at once without writing (bit-identical).
//! **Nyquist mode** (`n` even, `j = n/2`): its samples `(−1)^i` are read as the cosine
//! `cos(πx/Δx)` (as in [`crate::patch`]), damped by `exp(−D π²/Δx²)`.
//!
//! **With transport** ([`Relaxation::apply_with_transport`]): the pass's transport increment
//! (see [`crate::transport`]) is added and the sum relaxed, in one round trip:
//!
//! `û_k ← exp(−D k²) · (û_k + transport_factor(k, Δx) · κ (C_rr − τ) · N̂_c,k)`,
//!
//! i.e. exactly "transport, then relax" (the per-mode linear map the linear theory should use).
//!
//! **Cost.** One forward and one inverse complex FFT of length `n` per call, both for relaxation
//! alone and with transport: the two real series, less their means (the mean mode is kept as it
//! is and a uniform load moves nothing, so the round-off then scales with the fluctuations, not
//! with a road offset or a static load), are packed as `z = u + i·σN_c` (σ a power of two
//! that makes `σN_c` the size of the larger of the road and its increment, so neither channel
//! loses precision to the other; scaling by a power of two is exact) and separated by Hermitian symmetry, `Û_j = (Z_j + Z̄_{n−j})/2`,
//! `N̂_j = (Z_j − Z̄_{n−j})/(2iσ)`. The damping factors are recomputed only when `D` changes.
//! After [`Relaxation::new`] no call allocates.

use crate::RoadError;
use crate::transport::{Transport, transport_factor};
use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::TAU;
use std::sync::Arc;

/// The signed wavenumber `k = 2π j'/L` [rad/m] of ring mode (FFT bin) `j` of a ring of
/// `n_samples` samples at `spacing` Δx [m], `L = nΔx`: `j' = j` for `j ≤ n/2`, `j − n` above
/// (the Nyquist bin of an even `n` counts as `+n/2`, `k = π/Δx`).
pub fn mode_wavenumber(j: usize, n_samples: usize, spacing: f64) -> f64 {
    let signed = if j <= n_samples / 2 {
        j as f64
    } else {
        j as f64 - n_samples as f64
    };
    TAU * signed / (n_samples as f64 * spacing)
}

/// The relaxation's per-mode factor `exp(−D k²)` [-] for diffusivity `D` [m²] at wavenumber
/// `k` [rad/m].
pub fn relaxation_factor(k: f64, diffusivity: f64) -> f64 {
    (-diffusivity * k * k).exp()
}

/// The spectral engine of a ring of `n` samples at spacing Δx [m]: FFT plans, per-mode factors
/// and buffers, for relaxation and transport (see the module documentation).
#[derive(Clone)]
pub struct Relaxation {
    n_samples: usize,
    spacing: f64,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    /// `transport_factor(k_j, Δx)` for bins `0..=n/2`.
    transport: Vec<Complex64>,
    /// `exp(−D k_j²)/n` for bins `0..=n/2` at `damped_for` (the 1/n of the inverse FFT folded in).
    damping: Vec<f64>,
    /// The diffusivity `damping` holds (NaN before the first call).
    damped_for: f64,
    buffer: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl std::fmt::Debug for Relaxation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Relaxation")
            .field("n_samples", &self.n_samples)
            .field("spacing", &self.spacing)
            .finish_non_exhaustive()
    }
}

impl Relaxation {
    /// Plans the engine for `n_samples` samples at `spacing` Δx [m].
    ///
    /// Errors: `n_samples == 0`, or a spacing that is not positive and finite.
    pub fn new(n_samples: usize, spacing: f64) -> Result<Self, RoadError> {
        if n_samples == 0 {
            return Err(RoadError::TooFewSamples {
                what: "relaxation",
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
        let mut planner = FftPlanner::new();
        let forward = planner.plan_fft_forward(n_samples);
        let inverse = planner.plan_fft_inverse(n_samples);
        let scratch_len = forward
            .get_inplace_scratch_len()
            .max(inverse.get_inplace_scratch_len());
        let half = n_samples / 2 + 1;
        let transport = (0..half)
            .map(|j| transport_factor(mode_wavenumber(j, n_samples, spacing), spacing))
            .collect();
        Ok(Self {
            n_samples,
            spacing,
            forward,
            inverse,
            transport,
            damping: vec![0.0; half],
            damped_for: f64::NAN,
            buffer: vec![Complex64::new(0.0, 0.0); n_samples],
            scratch: vec![Complex64::new(0.0, 0.0); scratch_len],
        })
    }

    /// Number of samples n the engine is planned for.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }

    /// Sample spacing Δx [m].
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Relaxes `samples` (road elevations [m], one per ring sample) with diffusivity
    /// `diffusivity` D [m²]: every mode times `exp(−D k²)`. `D = 0` writes nothing. On error the
    /// samples are unchanged.
    ///
    /// Errors: `samples.len() != n`, a non-finite sample, D negative or not finite.
    pub fn apply(&mut self, samples: &mut [f64], diffusivity: f64) -> Result<(), RoadError> {
        check_diffusivity(diffusivity)?;
        let road = self.stats("relaxation samples", "sample", samples)?;
        if diffusivity == 0.0 {
            return Ok(());
        }
        self.round_trip(samples, road.mean, None, diffusivity)
    }

    /// Adds one pass's transport increment for the compression-positive cell-mean loads
    /// `compression` N_c [N] (one per sample; see [`crate::transport`] for the convention) and
    /// relaxes the sum with diffusivity D [m²], in one FFT round trip (see the module
    /// documentation). Nothing is written when neither acts (D = 0 and `κ(C_rr − τ) = 0` or all
    /// loads zero). On error the samples are unchanged.
    ///
    /// Errors: invalid transport parameters, D negative or not finite, a length other than n,
    /// a non-finite sample or load, or a non-finite result (overflow).
    pub fn apply_with_transport(
        &mut self,
        samples: &mut [f64],
        diffusivity: f64,
        transport: &Transport,
        compression: &[f64],
    ) -> Result<(), RoadError> {
        transport.validate()?;
        let coefficient = if transport.is_inactive() {
            0.0
        } else {
            transport.flux_per_load()
        };
        self.apply_with_flux(samples, diffusivity, coefficient, compression)
    }

    /// Adds the increment `Δu = −∂q/∂x` of the flux `q_i = c·w_i` [m²] (`coefficient` c times
    /// one value `w_i` per sample; the derivative spectral, as the transport's) and relaxes the
    /// sum with diffusivity D [m²], in one FFT round trip. A uniform `w` moves nothing. Nothing is
    /// written when neither acts. On error the samples are unchanged.
    ///
    /// Errors: D negative or not finite, a coefficient that is not finite, a length other than
    /// n, a non-finite sample or value, or a non-finite result (overflow).
    pub fn apply_with_flux(
        &mut self,
        samples: &mut [f64],
        diffusivity: f64,
        coefficient: f64,
        values: &[f64],
    ) -> Result<(), RoadError> {
        check_diffusivity(diffusivity)?;
        if !coefficient.is_finite() {
            return Err(RoadError::InvalidParameter {
                name: "flux coefficient",
                value: coefficient,
                reason: "must be finite",
            });
        }
        let road = self.stats("relaxation samples", "sample", samples)?;
        let load = self.stats("transport loads vs ring samples", "load", values)?;
        let moved = coefficient != 0.0 && load.deviation > 0.0;
        if !moved {
            if diffusivity == 0.0 {
                return Ok(());
            }
            return self.round_trip(samples, road.mean, None, diffusivity);
        }
        // the increment's scale |c|·max|w_{i+1} − w_i|/Δx ≈ max|Δu|
        let increment = coefficient.abs() * load.step / self.spacing;
        let sigma = balancing_scale(road.deviation.max(increment), load.deviation);
        let packed = Packed {
            loads: values,
            load_mean: load.mean,
            sigma,
            gain: coefficient / sigma,
        };
        self.round_trip(samples, road.mean, Some(packed), diffusivity)
    }

    /// FFT, per-mode map, inverse FFT, and the write-back after a finiteness check. `offset` is
    /// the samples' mean.
    ///
    /// The means are taken out before the transform (the mean mode is kept as it is, and the
    /// transport of a uniform load is zero), so the transform's round-off scales with the
    /// fluctuations, not with a large offset or static load.
    fn round_trip(
        &mut self,
        samples: &mut [f64],
        offset: f64,
        packed: Option<Packed<'_>>,
        diffusivity: f64,
    ) -> Result<(), RoadError> {
        self.set_damping(diffusivity);
        let gain = packed.as_ref().map_or(0.0, |p| p.gain);
        match &packed {
            Some(p) => {
                for ((z, &u), &load) in self.buffer.iter_mut().zip(samples.iter()).zip(p.loads) {
                    *z = Complex64::new(u - offset, p.sigma * (load - p.load_mean));
                }
            }
            None => {
                for (z, &u) in self.buffer.iter_mut().zip(samples.iter()) {
                    *z = Complex64::new(u - offset, 0.0);
                }
            }
        }
        self.forward
            .process_with_scratch(&mut self.buffer, &mut self.scratch);
        self.map_modes(gain);
        self.inverse
            .process_with_scratch(&mut self.buffer, &mut self.scratch);
        if let Some((index, z)) = self
            .buffer
            .iter()
            .enumerate()
            .find(|(_, z)| !(offset + z.re).is_finite())
        {
            return Err(RoadError::NonFinite {
                what: "relaxed or transported sample",
                index,
                value: offset + z.re,
            });
        }
        for (u, z) in samples.iter_mut().zip(&self.buffer) {
            *u = offset + z.re;
        }
        Ok(())
    }

    /// `Y_j = damping_j · (Û_j + gain · c_j · Ŵ_j)` on the packed spectrum `Z = Û + iŴ`, written
    /// Hermitian (`Y_{n−j} = conj Y_j`) so that the inverse transform is real.
    fn map_modes(&mut self, gain: f64) {
        let n = self.n_samples;
        let z = &mut self.buffer;
        // mean: Û_0 = Re Z_0, and the transport factor vanishes there
        z[0] = Complex64::new(self.damping[0] * z[0].re, 0.0);
        for j in 1..n.div_ceil(2) {
            let (a, b) = (z[j], z[n - j].conj());
            let u = 0.5 * (a + b);
            let w = Complex64::new(0.0, -0.5) * (a - b); // (a − b)/(2i)
            let y = self.damping[j] * (u + gain * self.transport[j] * w);
            z[j] = y;
            z[n - j] = y.conj();
        }
        if n % 2 == 0 && n > 1 {
            // Nyquist: self-paired, Û = Re Z; the transport factor is 0 there
            let j = n / 2;
            z[j] = Complex64::new(self.damping[j] * z[j].re, 0.0);
        }
    }

    /// Fills `damping` with `exp(−D k_j²)/n` unless it already holds D.
    fn set_damping(&mut self, diffusivity: f64) {
        if self.damped_for.to_bits() == diffusivity.to_bits() {
            return;
        }
        let inv_n = 1.0 / self.n_samples as f64;
        for (j, d) in self.damping.iter_mut().enumerate() {
            let k = mode_wavenumber(j, self.n_samples, self.spacing);
            *d = relaxation_factor(k, diffusivity) * inv_n;
        }
        self.damped_for = diffusivity;
    }

    /// Checks the length (n) and that every value (and their sum) is finite, and returns the
    /// series' statistics, in one pass.
    fn stats(
        &self,
        what: &'static str,
        item: &'static str,
        values: &[f64],
    ) -> Result<Stats, RoadError> {
        if values.len() != self.n_samples {
            return Err(RoadError::LengthMismatch {
                what,
                expected: self.n_samples,
                got: values.len(),
            });
        }
        let stats = Stats::of(values);
        if stats.mean.is_finite() && stats.deviation.is_finite() {
            return Ok(stats);
        }
        // a NaN or infinity makes the sum non-finite; find it (only on this error path)
        Err(
            match values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                Some((index, &value)) => RoadError::NonFinite {
                    what: item,
                    index,
                    value,
                },
                None => RoadError::NonFinite {
                    what: "sum of the values (overflow)",
                    index: values.len(),
                    value: stats.mean,
                },
            },
        )
    }
}

/// The load series packed into the imaginary part: `w = σ (N_c − N̄_c)`, and
/// `gain = κ(C_rr − τ)/σ`.
struct Packed<'a> {
    loads: &'a [f64],
    load_mean: f64,
    sigma: f64,
    gain: f64,
}

fn check_diffusivity(diffusivity: f64) -> Result<(), RoadError> {
    if diffusivity.is_finite() && diffusivity >= 0.0 {
        Ok(())
    } else {
        Err(RoadError::InvalidParameter {
            name: "diffusivity",
            value: diffusivity,
            reason: "must be non-negative and finite",
        })
    }
}

/// A series' mean, its largest deviation from the mean `max_i |v_i − v̄|` and its largest
/// periodic step `max_i |v_{i+1} − v_i|` (the mean is NaN or infinite if a value is).
struct Stats {
    mean: f64,
    deviation: f64,
    step: f64,
}

impl Stats {
    /// One pass over `values` (non-empty).
    fn of(values: &[f64]) -> Self {
        let (mut sum, mut lo, mut hi, mut step) = (0.0, values[0], values[0], 0.0_f64);
        let mut previous = values[values.len() - 1];
        for &v in values {
            sum += v;
            lo = lo.min(v);
            hi = hi.max(v);
            step = step.max((v - previous).abs());
            previous = v;
        }
        let mean = sum / values.len() as f64;
        Self {
            mean,
            deviation: (hi - mean).max(mean - lo),
            step,
        }
    }
}

/// A power of two σ [m/N] with `σ·max_load ≈ target` [m], `target = max(max|u − ū|, max|Δu|)`
/// (≈ 1 when both vanish), `max_load = max|N_c − N̄_c| > 0`.
///
/// Why: the packed transform leaks round-off between its channels, `ε|σN̂|` into the road and
/// `ε|û|` into the load. With `σN_c` of the size of the larger of the road and its increment,
/// the leak into the road is at most ε of that, and the leak into the load, once multiplied by
/// the transport gain `κ(C_rr − τ)/σ · k`, is ε of the increment: no channel loses precision to
/// the other. The exponent is clamped to the normal range, where a power of two is exact and
/// scaling by it loses nothing.
fn balancing_scale(target: f64, max_load: f64) -> f64 {
    let target = if target > 0.0 { target } else { 1.0 };
    let exponent = (target.log2() - max_load.log2())
        .round()
        .clamp(-1000.0, 1000.0) as i64;
    f64::from_bits(((exponent + 1023) as u64) << 52)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balancing_scale_is_a_power_of_two_near_the_ratio() {
        let s = balancing_scale(1e-3, 400.0);
        assert_eq!(s.to_bits() & ((1u64 << 52) - 1), 0);
        assert!((0.5..=2.0).contains(&(s * 400.0 / 1e-3)));
        assert!((0.5..=2.0).contains(&(balancing_scale(0.0, 8.0) * 8.0)));
    }

    #[test]
    fn wavenumbers_are_signed() {
        let dx = 0.1;
        assert_eq!(mode_wavenumber(0, 8, dx), 0.0);
        assert!((mode_wavenumber(4, 8, dx) - std::f64::consts::PI / dx).abs() < 1e-12);
        assert!((mode_wavenumber(5, 8, dx) + 3.0 * TAU / 0.8).abs() < 1e-12);
    }
}
