//! A road's displacement PSD over every resolved wavenumber, averaged in octave or third-octave
//! bands (the ISO 8608 presentation), and its dominant wavelength.
//!
//! # Estimate
//! A ring of `N` samples at spacing Δx has length `L = N·Δx` and resolves the spatial
//! frequencies `n_m = m/L` [cycles/m], `m = 1 … ⌊N/2⌋`, one bin `Δn = 1/L` apart. With the FFT
//! coefficients `c_m = X_m/N` (see the crate doc), the one-sided displacement PSD of bin m is
//!
//! `G_m = 2|c_m|²/Δn` for `0 < m < N/2`, and `G_{N/2} = |c_{N/2}|²/Δn` (Nyquist bin, even N),
//!
//! [unit² · m, e.g. m³ for samples in m] — the periodogram of the periodic profile, with no
//! window and no leakage (the ring is exactly one period). `G_m·Δn` is the variance in bin m, so
//! by Parseval the bins' (and the bands') powers add up to the profile's variance.
//!
//! # Bands
//! Base-2 fractional-octave bands referred to 1 cycle/m: band `j` of width `1/b` octave
//! (`b = 1` octave, `b = 3` third octave) has the centre `n_c = 2^(j/b)` cycles/m and the edges
//! `n_c·2^(∓1/(2b))`; bin m belongs to band `j = round(b·log₂ n_m)` (ties up), so every bin lies
//! in exactly one band. A band's PSD is the mean of its bins' `G_m` (the ISO 8608 band average),
//! its power the sum of their `G_m Δn`. The bands run from the one holding bin 1 to the one
//! holding the last bin; a band in between that holds no bin (possible at low frequencies, where
//! bins are wider than narrow bands) has `psd = None` and power 0.
//!
//! # Dominant wavelength
//! The wavelength `1/n_m` of the bin with the largest power `G_m Δn` (the first such bin on a
//! tie): the wave that carries the most variance.
//!
//! Plan once per ring with [`BandAnalyser::new`]; [`BandAnalyser::analyse`] then reuses its
//! buffers and allocates nothing.
//!
//! ## References
//! - ISO 8608:2016, *Mechanical vibration — Road surface profiles — Reporting of measured data*
//!   (PSD of displacement over spatial frequency, octave and third-octave band presentation).
//! - J. S. Bendat, A. G. Piersol, *Random Data*, 4th ed., Wiley 2010, §11.5 (one-sided
//!   periodogram normalisation).

use crate::{Analyser, SpectrumError};

/// The width of the bands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BandWidth {
    /// Octave bands (`b = 1`).
    Octave,
    /// Third-octave bands (`b = 3`).
    ThirdOctave,
}

impl BandWidth {
    /// Bands per octave `b`.
    pub fn per_octave(self) -> usize {
        match self {
            BandWidth::Octave => 1,
            BandWidth::ThirdOctave => 3,
        }
    }
}

/// One band's average PSD.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandPsd {
    /// Centre spatial frequency `n_c` [cycles/m].
    pub centre: f64,
    /// Lower edge [cycles/m].
    pub lower: f64,
    /// Upper edge [cycles/m].
    pub upper: f64,
    /// Number of ring bins in the band.
    pub bins: usize,
    /// Mean one-sided PSD of the band's bins [unit²·m, m³ for a profile in m]; `None` for a band
    /// without bins.
    pub psd: Option<f64>,
    /// Variance in the band [unit²].
    pub power: f64,
}

/// The band spectrum of one profile.
#[derive(Debug, Clone, PartialEq)]
pub struct BandAnalysis {
    /// The bands, lowest frequency first.
    pub bands: Vec<BandPsd>,
    /// Variance of the profile [unit²] (the sum of the bins' powers).
    pub variance: f64,
    /// Wavelength of the bin with the largest power [m].
    pub dominant_wavelength: f64,
    /// Its spatial frequency [cycles/m].
    pub dominant_frequency: f64,
    /// Its power [unit²].
    pub dominant_power: f64,
}

/// A planned band analysis of profiles of `N` samples at spacing Δx.
#[derive(Debug, Clone)]
pub struct BandAnalyser {
    analyser: Analyser,
    bins: Bins,
    bin_psd: Vec<f64>,
    result: BandAnalysis,
}

impl BandAnalyser {
    /// Plans the band analysis of `n_samples` samples at spacing `spacing` [m].
    ///
    /// Errors: fewer than 2 samples, or a spacing that is not positive and finite.
    pub fn new(n_samples: usize, spacing: f64, width: BandWidth) -> Result<Self, SpectrumError> {
        Self::with_length(n_samples, n_samples as f64 * spacing, width)
    }

    /// Plans the band analysis of `n_samples` samples over a ring of length `length` [m] (the
    /// spacing is `length / n_samples`): the dominant wavelength is then `length / m` exactly as
    /// a user computes it from the ring length (not from `N·Δx`, which rounds).
    ///
    /// Errors: fewer than 2 samples, or a length that is not positive and finite.
    pub fn with_length(
        n_samples: usize,
        length: f64,
        width: BandWidth,
    ) -> Result<Self, SpectrumError> {
        if !(length.is_finite() && length > 0.0) {
            return Err(SpectrumError::InvalidSpacing {
                spacing: length / n_samples as f64,
            });
        }
        if n_samples < 2 {
            return Err(SpectrumError::LengthMismatch {
                what: "band analysis samples (at least 2)",
                expected: 2,
                got: n_samples,
            });
        }
        let analyser = Analyser::new(n_samples, 1)?;
        let b = width.per_octave() as f64;
        let top = n_samples / 2;
        let index = |m: usize| -> i64 { (b * (m as f64 / length).log2() + 0.5).floor() as i64 };
        let (j_first, j_last) = (index(1), index(top));
        let bands: Vec<BandPsd> = (j_first..=j_last)
            .map(|j| {
                let centre = (j as f64 / b).exp2();
                let half = (0.5 / b).exp2();
                BandPsd {
                    centre,
                    lower: centre / half,
                    upper: centre * half,
                    bins: 0,
                    psd: None,
                    power: 0.0,
                }
            })
            .collect();
        let mut band_of_bin = vec![0; top + 1];
        let mut result = BandAnalysis {
            bands,
            variance: 0.0,
            dominant_wavelength: f64::NAN,
            dominant_frequency: f64::NAN,
            dominant_power: 0.0,
        };
        for (m, slot) in band_of_bin.iter_mut().enumerate().skip(1) {
            *slot = (index(m) - j_first) as usize;
            result.bands[*slot].bins += 1;
        }
        Ok(Self {
            analyser,
            bins: Bins {
                length,
                base: None,
                band_of_bin,
            },
            bin_psd: vec![0.0; top + 1],
            result,
        })
    }

    /// Plans the band analysis of `n_samples` samples over a ring of `ring_wavelengths` periods
    /// of `wavelength` [m]: the dominant wavelength of mode m is `λ·(n_w/m)`, so the mode of
    /// the base wavelength reads λ exactly (0.8 m, not 0.8·12/12 = 0.8000000000000002).
    ///
    /// Errors: as [`BandAnalyser::with_length`].
    pub fn with_ring(
        n_samples: usize,
        wavelength: f64,
        ring_wavelengths: usize,
        width: BandWidth,
    ) -> Result<Self, SpectrumError> {
        let mut analyser =
            Self::with_length(n_samples, wavelength * ring_wavelengths as f64, width)?;
        analyser.bins.base = Some((wavelength, ring_wavelengths));
        Ok(analyser)
    }

    /// Ring length `L = N·Δx` [m].
    pub fn length(&self) -> f64 {
        self.bins.length
    }

    /// Spatial frequency `n_m = m/L` [cycles/m] of bin m.
    pub fn frequency(&self, bin: usize) -> f64 {
        bin as f64 / self.bins.length
    }

    /// One-sided PSD `G_m` of bins m = 0..=N/2 from the last [`BandAnalyser::analyse`]
    /// (index 0, the mean, is 0).
    pub fn bin_psd(&self) -> &[f64] {
        &self.bin_psd
    }

    /// The band spectrum of `samples` (see the module doc); valid until the next call.
    ///
    /// Errors: wrong length or a non-finite sample.
    pub fn analyse(&mut self, samples: &[f64]) -> Result<&BandAnalysis, SpectrumError> {
        let c = self.analyser.coefficients(samples)?;
        self.bins.fill(c, &mut self.bin_psd, &mut self.result);
        Ok(&self.result)
    }

    /// [`BandAnalyser::analyse`] from the profile's normalised FFT coefficients `c_m = X_m/N`,
    /// m = 0..N−1 (an [`Analyser`]'s [`Analyser::coefficients`] of the samples): the same
    /// values bit for bit, without an FFT of its own.
    ///
    /// Errors: `c` not of the planned N.
    pub fn analyse_coefficients(
        &mut self,
        c: &[num_complex::Complex64],
    ) -> Result<&BandAnalysis, SpectrumError> {
        let n = self.analyser.n_samples();
        if c.len() != n {
            return Err(SpectrumError::LengthMismatch {
                what: "band analysis coefficients",
                expected: n,
                got: c.len(),
            });
        }
        self.bins.fill(c, &mut self.bin_psd, &mut self.result);
        Ok(&self.result)
    }
}

/// The planned bins of a [`BandAnalyser`].
#[derive(Debug, Clone)]
struct Bins {
    /// The ring length [m].
    length: f64,
    /// The ring as whole periods of a base wavelength `(λ [m], n_w)`, where known: the
    /// dominant wavelength is then `λ·(n_w/m)` (λ itself for m = n_w, not `λ·n_w/m` rounded).
    base: Option<(f64, usize)>,
    /// For every bin m = 1..=N/2, the index of its band in `result.bands`.
    band_of_bin: Vec<usize>,
}

impl Bins {
    /// The bins' PSDs into `bin_psd` and the bands, variance and dominant wavelength into
    /// `result`, from the coefficients `c` of N samples.
    fn fill(&self, c: &[num_complex::Complex64], bin_psd: &mut [f64], result: &mut BandAnalysis) {
        let n = c.len();
        let top = n / 2;
        for band in &mut result.bands {
            band.power = 0.0;
        }
        let (mut variance, mut best, mut best_power) = (0.0, 1, -1.0);
        for (m, z) in c.iter().enumerate().take(top + 1).skip(1) {
            let power = if 2 * m == n {
                z.norm_sqr()
            } else {
                2.0 * z.norm_sqr()
            };
            bin_psd[m] = power * self.length; // G_m = power / Δn
            result.bands[self.band_of_bin[m]].power += power;
            variance += power;
            if power > best_power {
                (best, best_power) = (m, power);
            }
        }
        for band in &mut result.bands {
            band.psd = (band.bins > 0).then(|| band.power * self.length / band.bins as f64);
        }
        result.variance = variance;
        result.dominant_frequency = best as f64 / self.length;
        result.dominant_wavelength = match self.base {
            Some((wavelength, periods)) => wavelength * (periods as f64 / best as f64),
            None => self.length / best as f64,
        };
        result.dominant_power = best_power.max(0.0);
    }
}
