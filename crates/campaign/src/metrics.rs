//! What a pavement engineer reads per pass: the road's IRI, RMS roughness, settlement, band
//! spectrum and dominant wavelength, and the lap's contact-force extremes.
//!
//! Everything is computed by calculators planned once per campaign ([`MetricsWork`]: the ASTM
//! E1926 IRI of [`washboard_road::iri`] and the third-octave band PSD of
//! [`washboard_spectrum::bands`]); a passage only reuses their buffers.
//!
//! **Definitions.**
//! - *IRI* [m/km]: the golden quarter car at 80 km/h in steady state on the ring (the road is
//!   periodic, so the standard's run-in is the periodic response);
//! - *RMS roughness* [m]: the standard deviation of the samples about their mean;
//! - *mean settlement* [m]: how far the road's mean has moved since the initial road,
//!   `mean(u₀) − mean(u_k)` (positive when the mean went down);
//! - *contact force* of sample i [N]: the sum of the static wheel loads minus the sample's
//!   window-mean dynamic load (tension positive, see [`washboard_passage::lap`]) — the total force the road carries while the load
//!   window covers it. For a single wheel its minimum is the lap's `min_contact_force`; for a
//!   half car it is the total over both wheels (one wheel may lift off while the total stays
//!   positive, which `min_contact_force` reports);
//! - *lift-off fraction* [-]: the fraction of samples whose contact force is below zero (glued
//!   contact); under unilateral contact, where the force cannot be negative, the fraction of the
//!   ring the wheel flew over, `1 − contact_fraction` of the worst wheel (set by the campaign
//!   from the lap's flights).

use serde::{Deserialize, Serialize};
use washboard_error::Error;
use washboard_road::Iri;
use washboard_spectrum::{BandAnalyser, BandWidth};

/// The road's metrics after one passage (or of the initial road).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadMetrics {
    /// International Roughness Index [m/km].
    pub iri: f64,
    /// RMS roughness about the mean [m].
    pub rms: f64,
    /// Mean settlement since the initial road [m] (positive down).
    pub settlement: f64,
    /// Wavelength of the FFT bin carrying the most variance [m].
    pub dominant_wavelength: f64,
    /// Third-octave band PSD [m³] per band of [`MetricsWork::band_centres`] (`None`: a band
    /// holding no FFT bin).
    pub bands: Vec<Option<f64>>,
}

/// The contact forces of one lap over the samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactMetrics {
    /// Smallest total contact force over the samples [N].
    pub min: f64,
    /// Largest total contact force over the samples [N].
    pub max: f64,
    /// Fraction of samples whose total contact force is below zero [-].
    pub lift_off_fraction: f64,
}

/// One passage's metrics: the road after it and the lap's contact forces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassMetrics {
    /// The road after the passage.
    pub road: RoadMetrics,
    /// The lap's contact forces.
    pub contact: ContactMetrics,
}

/// The planned calculators and the initial road's mean.
pub struct MetricsWork {
    iri: Iri,
    bands: BandAnalyser,
    initial_mean: f64,
    static_total: f64,
}

fn mean(samples: &[f64]) -> f64 {
    samples.iter().sum::<f64>() / samples.len() as f64
}

impl MetricsWork {
    /// Plans the metrics of a ring of `initial.len()` samples at `spacing` [m] that holds
    /// `periods` = (λ [m], n_w) whole base wavelengths (the wavelengths read are fractions of
    /// it), settlement measured from `initial`, with the vehicle's static wheel loads
    /// `static_loads` [N].
    pub fn new(
        initial: &[f64],
        spacing: f64,
        periods: (f64, usize),
        static_loads: &[f64],
    ) -> Result<Self, Error> {
        let (wavelength, ring_wavelengths) = periods;
        Ok(Self {
            iri: Iri::new(initial.len(), spacing)?,
            bands: BandAnalyser::with_ring(
                initial.len(),
                wavelength,
                ring_wavelengths,
                BandWidth::ThirdOctave,
            )?,
            initial_mean: mean(initial),
            static_total: static_loads.iter().sum(),
        })
    }

    /// Centre spatial frequencies of the bands [cycles/m], in the order of
    /// [`RoadMetrics::bands`].
    pub fn band_centres(&mut self, samples: &[f64]) -> Result<Vec<f64>, Error> {
        Ok(self
            .bands
            .analyse(samples)?
            .bands
            .iter()
            .map(|b| b.centre)
            .collect())
    }

    /// The metrics of the road `samples` [m].
    pub fn road(&mut self, samples: &[f64]) -> Result<RoadMetrics, Error> {
        self.road_with(samples, Vec::new())
    }

    /// [`Self::road`] with the band PSDs written into `bands` (cleared first; no allocation
    /// when it has room for every band).
    pub fn road_with(
        &mut self,
        samples: &[f64],
        bands: Vec<Option<f64>>,
    ) -> Result<RoadMetrics, Error> {
        self.road_from(samples, None, bands)
    }

    /// [`Self::road_with`], the band PSDs read from `coefficients` where given: the samples'
    /// normalised FFT coefficients `c_m = X_m/N` (an [`washboard_spectrum::Analyser`]'s), so
    /// that the bands need no FFT of their own (the same values bit for bit).
    pub fn road_from(
        &mut self,
        samples: &[f64],
        coefficients: Option<&[num_complex::Complex64]>,
        mut bands: Vec<Option<f64>>,
    ) -> Result<RoadMetrics, Error> {
        let iri = self.iri.compute(samples)?;
        let m = mean(samples);
        let rms =
            (samples.iter().map(|u| (u - m).powi(2)).sum::<f64>() / samples.len() as f64).sqrt();
        let analysis = match coefficients {
            Some(c) => self.bands.analyse_coefficients(c)?,
            None => self.bands.analyse(samples)?,
        };
        Ok(RoadMetrics {
            iri,
            rms,
            settlement: self.initial_mean - m,
            dominant_wavelength: analysis.dominant_wavelength,
            bands: {
                bands.clear();
                bands.extend(analysis.bands.iter().map(|b| b.psd));
                bands
            },
        })
    }

    /// The contact forces of a lap with the window-mean loads `loads` [N] (tension positive,
    /// summed over the wheels).
    pub fn contact(&self, loads: &[f64]) -> ContactMetrics {
        self.contact_with(loads, self.static_total)
    }

    /// [`Self::contact`] for a vehicle whose static wheel loads sum to `static_total` [N] (a
    /// traffic class other than the one the calculators were planned with).
    pub fn contact_with(&self, loads: &[f64], static_total: f64) -> ContactMetrics {
        let (mut min, mut max, mut lifted) = (f64::INFINITY, f64::NEG_INFINITY, 0usize);
        for &load in loads {
            let force = static_total - load;
            min = min.min(force);
            max = max.max(force);
            lifted += usize::from(force < 0.0);
        }
        ContactMetrics {
            min,
            max,
            lift_off_fraction: lifted as f64 / loads.len() as f64,
        }
    }
}
