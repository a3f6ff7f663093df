//! The periodic sampled road ring.

use crate::{HarmonicRoad, PeriodicCubicSpline, RoadError, RoadProfile};
use std::f64::consts::TAU;

/// The periodic sampled road: `n_w` base wavelengths λ [m], `n` samples per wavelength, samples
/// `u_i` [m] at `x_i = i·Δx`, `Δx = λ/n`, `i = 0..N−1`, `N = n_w·n`; ring length `L = N·Δx` [m].
///
/// The ring owns the profile; a snapshot is a clone (or [`Ring::samples`]`.to_vec()`).
#[derive(Debug, Clone, PartialEq)]
pub struct Ring {
    wavelength: f64,
    ring_wavelengths: usize,
    samples_per_wavelength: usize,
    samples: Vec<f64>,
}

impl Ring {
    /// Samples the harmonic road on a ring of `ring_wavelengths` of its wavelengths, with
    /// `samples_per_wavelength` samples each.
    ///
    /// Errors: a count of zero, or a wavelength/amplitude/phase that is not finite (wavelength
    /// also positive).
    pub fn from_harmonic(
        road: &HarmonicRoad,
        ring_wavelengths: usize,
        samples_per_wavelength: usize,
    ) -> Result<Self, RoadError> {
        check_wavelength(road.wavelength)?;
        for (name, value) in [("amplitude", road.amplitude), ("phase", road.phase)] {
            if !value.is_finite() {
                return Err(RoadError::InvalidParameter {
                    name,
                    value,
                    reason: "must be finite",
                });
            }
        }
        check_counts(ring_wavelengths, samples_per_wavelength)?;
        let h = road.wavelength / samples_per_wavelength as f64;
        let n = ring_wavelengths * samples_per_wavelength;
        let samples = (0..n).map(|i| road.elevation(i as f64 * h)).collect();
        Ok(Self {
            wavelength: road.wavelength,
            ring_wavelengths,
            samples_per_wavelength,
            samples,
        })
    }

    /// A ring from its samples [m] (sample `i` at `i·λ/n`), holding `ring_wavelengths` base
    /// wavelengths of `wavelength` λ [m]; `samples.len()` must be a positive multiple of
    /// `ring_wavelengths`.
    ///
    /// Errors: non-positive or non-finite wavelength, zero counts, a length that is not a multiple
    /// of `ring_wavelengths`, or a non-finite sample.
    pub fn from_samples(
        wavelength: f64,
        ring_wavelengths: usize,
        samples: Vec<f64>,
    ) -> Result<Self, RoadError> {
        check_wavelength(wavelength)?;
        if ring_wavelengths == 0 || samples.is_empty() || samples.len() % ring_wavelengths != 0 {
            return Err(RoadError::NotDivisible {
                samples: samples.len(),
                ring_wavelengths,
            });
        }
        if let Some((index, &value)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(RoadError::NonFinite {
                what: "sample",
                index,
                value,
            });
        }
        let samples_per_wavelength = samples.len() / ring_wavelengths;
        Ok(Self {
            wavelength,
            ring_wavelengths,
            samples_per_wavelength,
            samples,
        })
    }

    /// A ring from samples [m] at spacing `spacing` [m] holding `ring_wavelengths` base
    /// wavelengths: λ = N·Δx / n_w (e.g. a profile read by [`crate::io::read_csv`]).
    ///
    /// Errors as [`Ring::from_samples`], and a spacing that is not positive and finite.
    pub fn from_spaced_samples(
        spacing: f64,
        ring_wavelengths: usize,
        samples: Vec<f64>,
    ) -> Result<Self, RoadError> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(RoadError::InvalidParameter {
                name: "spacing",
                value: spacing,
                reason: "must be positive and finite",
            });
        }
        if ring_wavelengths == 0 || samples.is_empty() || samples.len() % ring_wavelengths != 0 {
            return Err(RoadError::NotDivisible {
                samples: samples.len(),
                ring_wavelengths,
            });
        }
        let wavelength = spacing * (samples.len() / ring_wavelengths) as f64;
        Self::from_samples(wavelength, ring_wavelengths, samples)
    }

    /// Base wavelength λ [m].
    pub fn wavelength(&self) -> f64 {
        self.wavelength
    }

    /// Base wavenumber `Ω_w = 2π/λ` [rad/m].
    pub fn wavenumber(&self) -> f64 {
        TAU / self.wavelength
    }

    /// Number of base wavelengths on the ring, n_w.
    pub fn ring_wavelengths(&self) -> usize {
        self.ring_wavelengths
    }

    /// Samples per base wavelength, n.
    pub fn samples_per_wavelength(&self) -> usize {
        self.samples_per_wavelength
    }

    /// Number of samples N = n_w·n.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Always `false`: a ring holds at least one sample.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Sample spacing Δx = λ/n [m].
    pub fn spacing(&self) -> f64 {
        self.wavelength / self.samples_per_wavelength as f64
    }

    /// Ring length L = N·Δx = n_w·λ [m].
    pub fn length(&self) -> f64 {
        self.wavelength * self.ring_wavelengths as f64
    }

    /// Position `x_i = i·Δx` [m] of sample `i`.
    pub fn position(&self, i: usize) -> f64 {
        i as f64 * self.spacing()
    }

    /// The samples u_i [m].
    pub fn samples(&self) -> &[f64] {
        &self.samples
    }

    /// Mutable access to the samples u_i [m] (e.g. for a filter); keep them finite.
    pub fn samples_mut(&mut self) -> &mut [f64] {
        &mut self.samples
    }

    /// A copy of the current profile (the samples), e.g. a checkpoint after a pass.
    pub fn snapshot(&self) -> Vec<f64> {
        self.samples.clone()
    }

    /// The periodic cubic spline through the samples (what a wheel reads).
    ///
    /// Errors: fewer than [`PeriodicCubicSpline::MIN_SAMPLES`] samples, or a non-finite sample
    /// (possible only after [`Ring::samples_mut`]).
    pub fn spline(&self) -> Result<PeriodicCubicSpline, RoadError> {
        PeriodicCubicSpline::new(&self.samples, self.spacing())
    }
}

fn check_wavelength(wavelength: f64) -> Result<(), RoadError> {
    if wavelength.is_finite() && wavelength > 0.0 {
        Ok(())
    } else {
        Err(RoadError::InvalidParameter {
            name: "wavelength",
            value: wavelength,
            reason: "must be positive and finite",
        })
    }
}

fn check_counts(ring_wavelengths: usize, samples_per_wavelength: usize) -> Result<(), RoadError> {
    for (name, value) in [
        ("ring_wavelengths", ring_wavelengths),
        ("samples_per_wavelength", samples_per_wavelength),
    ] {
        if value == 0 {
            return Err(RoadError::InvalidParameter {
                name,
                value: value as f64,
                reason: "must be at least 1",
            });
        }
    }
    Ok(())
}

/// `x.rem_euclid(length)` bit for bit: a position wrapped onto a ring of length `length` [m],
/// in `[0, length)` (NaN for a non-finite `x`), without the slow `fmod` call (a bit loop in
/// software) where `x` lies near the ring or a few laps ahead of it, as the positions `v t` of a
/// multi-lap integration do.
///
/// Why the bits are `fmod`'s: the remainder `r = x − kL` of the integer quotient `k` is exactly
/// representable (the theorem that makes `fmod` exact), so any computation of it with a single
/// rounding of an exact intermediate returns it exactly:
/// - `−L < x < 2L`: `r` is `x`, `x + L` or `x − L` (the last exact by Sterbenz);
/// - `2L ≤ x < 2²⁶ L`: with `L = L_hi + L_lo` split into 26-bit halves (Veltkamp), `k < 2²⁶`
///   makes `k L_hi` and `k L_lo` exact products, `x − k L_hi` is exact (Sterbenz: `k ≥ 2` keeps
///   `k L_hi` within a factor 2 of `x`), and subtracting `k L_lo` rounds the exact `r` once; a
///   quotient `⌊x/L⌋` rounded one off is corrected by `± L`, again one rounding of the exact `r`.
///
/// `x = −L` itself (remainder −0), other negative `x` and farther `x` take `rem_euclid`.
#[inline]
pub fn wrap_onto_ring(x: f64, length: f64) -> f64 {
    if (0.0..length).contains(&x) {
        x
    } else if x < 0.0 && x > -length {
        // fmod(x, L) = x here, and rem_euclid adds L to a negative remainder
        x + length
    } else if (length..2.0 * length).contains(&x) {
        x - length
    } else if x >= 2.0 * length && x < LAPS_SPLIT * length && length.is_finite() {
        laps_wrap(x, length)
    } else {
        far_wrap(x, length)
    }
}

/// `2²⁶`: the quotients below it times a 26-bit half of `L` are exact products.
const LAPS_SPLIT: f64 = 67_108_864.0;

/// The remainder of `2L ≤ x < 2²⁶ L` with exact products (see [`wrap_onto_ring`]).
#[inline]
fn laps_wrap(x: f64, length: f64) -> f64 {
    // Veltkamp's split: hi has at most 26 significant bits, lo = L − hi exactly, also ≤ 26 bits
    let c = 134_217_729.0 * length; // 2²⁷ + 1
    let hi = c - (c - length);
    let lo = length - hi;
    let k = (x / length).floor();
    let r = (x - k * hi) - k * lo;
    if r < 0.0 {
        r + length
    } else if r >= length {
        r - length
    } else {
        r
    }
}

/// `rem_euclid` out of line: inlined, its `frem` counts as free of side effects, and the
/// compiler computed it (an `fmod` call) on every path of [`wrap_onto_ring`] to select a result.
#[cold]
#[inline(never)]
fn far_wrap(x: f64, length: f64) -> f64 {
    x.rem_euclid(length)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_of_a_harmonic_ring() {
        let road = HarmonicRoad {
            amplitude: 0.01,
            wavelength: 2.0,
            phase: 0.0,
        };
        let ring = Ring::from_harmonic(&road, 4, 32).unwrap();
        assert_eq!(ring.len(), 128);
        assert_eq!(ring.spacing(), 2.0 / 32.0);
        assert_eq!(ring.length(), 8.0);
        assert_eq!(ring.samples()[0], 0.01);
        // sample 8 is a quarter wavelength: cos(π/2) = 6e-17 relative, round-off
        assert!(ring.samples()[8].abs() <= 1e-15 * road.amplitude);
        let again = Ring::from_spaced_samples(ring.spacing(), 4, ring.snapshot()).unwrap();
        assert_eq!(again, ring);
    }

    #[test]
    fn rejects_bad_rings() {
        let road = HarmonicRoad {
            amplitude: 0.01,
            wavelength: -2.0,
            phase: 0.0,
        };
        assert!(matches!(
            Ring::from_harmonic(&road, 4, 32),
            Err(RoadError::InvalidParameter { .. })
        ));
        assert!(matches!(
            Ring::from_samples(1.0, 3, vec![0.0; 10]),
            Err(RoadError::NotDivisible {
                samples: 10,
                ring_wavelengths: 3
            })
        ));
        assert!(matches!(
            Ring::from_samples(1.0, 1, vec![0.0, f64::INFINITY]),
            Err(RoadError::NonFinite { index: 1, .. })
        ));
    }

    #[test]
    fn wrap_has_the_bits_of_rem_euclid() {
        let length = 2048.0 * (std::f64::consts::TAU / 256.0);
        let step = length / 997.0;
        let mut cases = vec![
            0.0,
            -0.0,
            length,
            -length,
            2.0 * length,
            -2.0 * length,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            length - length * f64::EPSILON,
            -length + length * f64::EPSILON,
            1e300,
            -1e300,
        ];
        cases.extend((-3000..3000).map(|i| i as f64 * step + 0.123));
        // many laps ahead (a multi-lap integration's v t), exact multiples and their neighbours,
        // up to and past the split's range
        cases.extend((0..20_000).map(|i| (i as f64).powf(1.7) * 0.618_033_988_749_895 * length));
        for k in [2.0, 3.0, 7.0, 1e3, 12345.0, 1e6, 6.7e7, 1e9] {
            let x = k * length;
            cases.extend([x, x.next_up(), x.next_down(), x + 0.5 * length]);
        }
        // rings of other lengths, down to a rounding-heavy one
        for l in [1.0, 0.1, 3.0e-3, std::f64::consts::TAU, 1e5] {
            for i in 0..2000 {
                let x = i as f64 * 1.000_000_123_456_7 * l + l / 3.0;
                assert_eq!(
                    wrap_onto_ring(x, l).to_bits(),
                    x.rem_euclid(l).to_bits(),
                    "x = {x:e}, L = {l:e}"
                );
            }
        }
        for x in cases {
            assert_eq!(
                wrap_onto_ring(x, length).to_bits(),
                x.rem_euclid(length).to_bits(),
                "x = {x:e}"
            );
        }
    }

    proptest::proptest! {
        /// Any position up to and past the split's range on any ring length: the bits of
        /// `rem_euclid`.
        #[test]
        fn wrap_is_rem_euclid_anywhere(
            laps in -3.0..1e8_f64,
            length in 1e-6..1e6_f64,
        ) {
            let x = laps * length;
            proptest::prop_assert_eq!(
                wrap_onto_ring(x, length).to_bits(),
                x.rem_euclid(length).to_bits()
            );
        }
    }
}
