//! The planned FFT analyser of ring profiles.

use crate::SpectrumError;
use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::TAU;
use std::sync::Arc;

/// One harmonic of a profile: `A cos(j Ω_w x + φ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Amplitude A_j ≥ 0 [unit of the samples, e.g. m or N].
    pub amplitude: f64,
    /// Phase φ_j [rad] in (−π, π].
    pub phase: f64,
    /// Complex Fourier coefficient `c = X_bin/N` [unit of the samples]; `A = 2|c|`, `φ = arg c`
    /// (Nyquist bin: `A = |c|`).
    pub coefficient: Complex64,
}

/// A full analysis of one profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// Mean A_0 = c_0 [unit of the samples].
    pub mean: f64,
    /// Harmonics j = 1..=count (index 0 is harmonic 1).
    pub harmonics: Vec<Harmonic>,
    /// Variance `(1/N) Σ (u_i − mean)²` [unit²].
    pub variance: f64,
    /// Variance outside the tracked harmonics [unit²]: `Σ |c_m|²` over bins `m ≠ 0` that are not
    /// `±j·n_w`, j = 1..=count.
    pub untracked_variance: f64,
    /// `untracked_variance / variance` [-] (0 for a flat profile): the energy outside the tracked
    /// harmonics and the mean.
    pub untracked_fraction: f64,
}

/// A forward FFT of `N` samples planned once (with its buffer and scratch) for a ring of `n_w`
/// base wavelengths.
#[derive(Clone)]
pub struct Analyser {
    n_samples: usize,
    ring_wavelengths: usize,
    fft: Arc<dyn Fft<f64>>,
    buffer: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl std::fmt::Debug for Analyser {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Analyser")
            .field("n_samples", &self.n_samples)
            .field("ring_wavelengths", &self.ring_wavelengths)
            .finish_non_exhaustive()
    }
}

impl Analyser {
    /// Plans the analysis of `n_samples` samples on a ring of `ring_wavelengths` base
    /// wavelengths.
    ///
    /// Errors: `n_samples` not a positive multiple of `ring_wavelengths` (or either zero).
    pub fn new(n_samples: usize, ring_wavelengths: usize) -> Result<Self, SpectrumError> {
        if n_samples == 0 || ring_wavelengths == 0 || n_samples % ring_wavelengths != 0 {
            return Err(SpectrumError::NotDivisible {
                samples: n_samples,
                ring_wavelengths,
            });
        }
        let fft = FftPlanner::new().plan_fft_forward(n_samples);
        let scratch = vec![Complex64::new(0.0, 0.0); fft.get_inplace_scratch_len()];
        Ok(Self {
            n_samples,
            ring_wavelengths,
            fft,
            buffer: vec![Complex64::new(0.0, 0.0); n_samples],
            scratch,
        })
    }

    /// Number of samples N.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }

    /// Number of base wavelengths on the ring, n_w.
    pub fn ring_wavelengths(&self) -> usize {
        self.ring_wavelengths
    }

    /// The most harmonics the ring resolves: `floor((N/2) / n_w)`.
    pub fn max_harmonics(&self) -> usize {
        (self.n_samples / 2) / self.ring_wavelengths
    }

    /// FFT bin `j·n_w` of harmonic `j`.
    pub fn bin(&self, harmonic: usize) -> usize {
        harmonic * self.ring_wavelengths
    }

    /// The normalised coefficients `c_m = X_m/N`, m = 0..N−1, of `samples` (valid until the next
    /// call).
    ///
    /// Errors: wrong length or a non-finite sample.
    pub fn coefficients(&mut self, samples: &[f64]) -> Result<&[Complex64], SpectrumError> {
        if samples.len() != self.n_samples {
            return Err(SpectrumError::LengthMismatch {
                what: "analyser samples",
                expected: self.n_samples,
                got: samples.len(),
            });
        }
        if let Some((index, &value)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SpectrumError::NonFinite { index, value });
        }
        let inv_n = 1.0 / self.n_samples as f64;
        for (z, &u) in self.buffer.iter_mut().zip(samples) {
            *z = Complex64::new(u * inv_n, 0.0);
        }
        self.fft
            .process_with_scratch(&mut self.buffer, &mut self.scratch);
        Ok(&self.buffer)
    }

    /// One-sided amplitude spectrum of `samples` for bins m = 0..=N/2 (the bins of
    /// [`wavenumbers`]): `|c_0|` for the mean, `2|c_m|` for 0 < m < N/2, `|c_{N/2}|` at the Nyquist
    /// bin of an even N — the amplitude of the cosine at wavenumber `k_m` [unit of the samples].
    ///
    /// Errors: wrong length or a non-finite sample.
    pub fn amplitude_spectrum(&mut self, samples: &[f64]) -> Result<Vec<f64>, SpectrumError> {
        let n = self.n_samples;
        let c = self.coefficients(samples)?;
        Ok((0..=n / 2)
            .map(|m| {
                if m == 0 || 2 * m == n {
                    c[m].norm()
                } else {
                    2.0 * c[m].norm()
                }
            })
            .collect())
    }

    /// Harmonics j = 1..=count of `samples` (index 0 is harmonic 1).
    ///
    /// Errors: wrong length, a non-finite sample, or `count > max_harmonics()`.
    pub fn harmonics(
        &mut self,
        samples: &[f64],
        count: usize,
    ) -> Result<Vec<Harmonic>, SpectrumError> {
        Ok(self.analyse(samples, count)?.harmonics)
    }

    /// Mean, harmonics j = 1..=count and the variance outside them.
    ///
    /// Errors: as [`Analyser::harmonics`].
    pub fn analyse(&mut self, samples: &[f64], count: usize) -> Result<Analysis, SpectrumError> {
        let mut analysis = Analysis {
            mean: 0.0,
            harmonics: Vec::with_capacity(count),
            variance: 0.0,
            untracked_variance: 0.0,
            untracked_fraction: 0.0,
        };
        self.analyse_into(samples, count, &mut analysis)?;
        Ok(analysis)
    }

    /// [`Analyser::analyse`] into `analysis`, reusing its harmonics' storage (no allocation once
    /// it holds `count`); the same values bit for bit. On error `analysis` is unchanged.
    ///
    /// Errors: as [`Analyser::harmonics`].
    pub fn analyse_into(
        &mut self,
        samples: &[f64],
        count: usize,
        analysis: &mut Analysis,
    ) -> Result<(), SpectrumError> {
        self.analyse_keeping(samples, count, analysis).map(|_| ())
    }

    /// [`Analyser::analyse_into`], returning the normalised coefficients `c_m = X_m/N` it read
    /// (as [`Analyser::coefficients`]; valid until the next call), so that another analysis of
    /// the same samples (a [`crate::BandAnalyser::analyse_coefficients`]) needs no FFT of its
    /// own.
    ///
    /// Errors: as [`Analyser::harmonics`].
    pub fn analyse_keeping(
        &mut self,
        samples: &[f64],
        count: usize,
        analysis: &mut Analysis,
    ) -> Result<&[Complex64], SpectrumError> {
        let max = self.max_harmonics();
        if count > max {
            return Err(SpectrumError::TooManyHarmonics {
                requested: count,
                max,
                samples: self.n_samples,
                ring_wavelengths: self.ring_wavelengths,
            });
        }
        let n_w = self.ring_wavelengths;
        let c = self.coefficients(samples)?;
        fill_analysis(c, n_w, count, analysis);
        Ok(c)
    }
}

/// Harmonics j = 1..=count (bin `j·n_w`), mean and variances of the coefficients `c` into
/// `analysis` (its harmonics' storage reused); `c.len()` is a multiple of `n_w`.
fn fill_analysis(c: &[Complex64], n_w: usize, count: usize, analysis: &mut Analysis) {
    let n = c.len();
    analysis.harmonics.clear();
    analysis.harmonics.extend((1..=count).map(|j| {
        let coefficient = c[j * n_w];
        let nyquist = 2 * j * n_w == n;
        let amplitude = if nyquist {
            coefficient.norm()
        } else {
            2.0 * coefficient.norm()
        };
        Harmonic {
            amplitude,
            phase: phase_of(coefficient),
            coefficient,
        }
    }));
    let tracked_limit = count * n_w;
    let (mut variance, mut untracked) = (0.0, 0.0);
    // Bin m is tracked where its folded index min(m, N − m) is a multiple of n_w up to the
    // limit; N is a multiple of n_w, so N − m is one exactly where m is: `phase` = m mod n_w,
    // kept as m goes (no division per bin).
    let mut phase = 0usize;
    for (m, z) in c.iter().enumerate().skip(1) {
        phase = if phase + 1 == n_w { 0 } else { phase + 1 };
        let e = z.norm_sqr();
        variance += e;
        let folded = m.min(n - m);
        if !(phase == 0 && folded <= tracked_limit) {
            untracked += e;
        }
    }
    let fraction = if variance > 0.0 {
        untracked / variance
    } else {
        0.0
    };
    analysis.mean = c[0].re;
    analysis.variance = variance;
    analysis.untracked_variance = untracked;
    analysis.untracked_fraction = fraction;
}

/// `arg z` in (−π, π] (`atan2` gives −π for a negative real with −0 imaginary part).
fn phase_of(z: Complex64) -> f64 {
    let p = z.im.atan2(z.re);
    if p == -std::f64::consts::PI {
        std::f64::consts::PI
    } else {
        p
    }
}

/// Wavenumbers `k_m = 2π m/(N·Δx)` [rad/m] of FFT bins m = 0..=N/2 for `n_samples` N samples at
/// spacing `spacing` Δx [m] (the last is the Nyquist wavenumber π/Δx for even N). `spacing` must
/// be positive and finite for the values to mean anything; N = 0 gives an empty vector.
pub fn wavenumbers(n_samples: usize, spacing: f64) -> Vec<f64> {
    if n_samples == 0 {
        return Vec::new();
    }
    let dk = TAU / (n_samples as f64 * spacing);
    (0..=n_samples / 2).map(|m| m as f64 * dk).collect()
}
