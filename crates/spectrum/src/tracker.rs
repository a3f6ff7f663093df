//! Harmonic tracking over passes.

use crate::{Analyser, Harmonic, SpectrumError};
use std::f64::consts::{PI, TAU};

/// Wraps a phase [rad] to (−π, π] (values already there are returned unchanged).
pub fn wrap_phase(phase: f64) -> f64 {
    if phase > -PI && phase <= PI {
        phase
    } else {
        PI - (PI - phase).rem_euclid(TAU)
    }
}

/// The change of one harmonic over one pass k (from row k−1 to row k).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassChange {
    /// Amplification `V = A_j(k)/A_j(k−1)` [-] (IEEE inf/NaN if `A_j(k−1) = 0`).
    pub v: f64,
    /// Phase change `Δε = φ_j(k) − φ_j(k−1)` [rad], wrapped to (−π, π].
    pub delta_eps: f64,
}

/// Accumulates the harmonics of the road after each pass: row 0 the initial road, row k the road
/// after k vehicles (the road the (k+1)-th vehicle meets).
///
/// The phase of a harmonic whose amplitude is at round-off is noise, and so are its V and Δε.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tracker {
    count: usize,
    rows: Vec<Vec<Harmonic>>,
}

impl Tracker {
    /// A tracker of harmonics 1..=count with no rows yet.
    pub fn new(count: usize) -> Self {
        Self {
            count,
            rows: Vec::new(),
        }
    }

    /// Reserves room for `additional` more rows (the outer list; each row is the caller's
    /// vector), so pushing them does not regrow it.
    pub fn reserve(&mut self, additional: usize) {
        self.rows.reserve(additional);
    }

    /// Number of tracked harmonics.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Appends one row (harmonics 1..=count).
    ///
    /// Errors: `harmonics.len() != count`.
    pub fn push(&mut self, harmonics: Vec<Harmonic>) -> Result<(), SpectrumError> {
        if harmonics.len() != self.count {
            return Err(SpectrumError::LengthMismatch {
                what: "tracker row",
                expected: self.count,
                got: harmonics.len(),
            });
        }
        self.rows.push(harmonics);
        Ok(())
    }

    /// Analyses `samples` with `analyser` and appends the row.
    ///
    /// Errors: those of [`Analyser::harmonics`].
    pub fn record(
        &mut self,
        analyser: &mut Analyser,
        samples: &[f64],
    ) -> Result<(), SpectrumError> {
        let row = analyser.harmonics(samples, self.count)?;
        self.push(row)
    }

    /// The rows recorded so far (row k: harmonics 1..=count after k passes).
    pub fn rows(&self) -> &[Vec<Harmonic>] {
        &self.rows
    }

    /// Number of passes recorded: rows − 1 (0 with no rows).
    pub fn passes(&self) -> usize {
        self.rows.len().saturating_sub(1)
    }

    /// V and Δε of harmonic `harmonic` (1-based) for every pass k = 1..=passes.
    ///
    /// Errors: `harmonic` not in 1..=count.
    pub fn per_pass(&self, harmonic: usize) -> Result<Vec<PassChange>, SpectrumError> {
        let col = self.column(harmonic)?;
        Ok(self
            .rows
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0][col], w[1][col]);
                PassChange {
                    v: b.amplitude / a.amplitude,
                    delta_eps: wrap_phase(b.phase - a.phase),
                }
            })
            .collect())
    }

    /// Amplitudes A_j(k)/A_1(0) [-]: one row per recorded pass (row 0 the initial road), one
    /// column per harmonic j = 1..=count.
    ///
    /// Errors: no rows, or an initial base amplitude of zero.
    pub fn amplitude_table(&self) -> Result<Vec<Vec<f64>>, SpectrumError> {
        let base = match self.rows.first().and_then(|r| r.first()) {
            Some(h) if h.amplitude > 0.0 => h.amplitude,
            Some(h) => {
                return Err(SpectrumError::NoBaseAmplitude {
                    amplitude: h.amplitude,
                });
            }
            None => return Err(SpectrumError::NoBaseAmplitude { amplitude: 0.0 }),
        };
        Ok(self
            .rows
            .iter()
            .map(|r| r.iter().map(|h| h.amplitude / base).collect())
            .collect())
    }

    /// Phases φ_j(k) [rad], same shape as [`Tracker::amplitude_table`].
    pub fn phase_table(&self) -> Vec<Vec<f64>> {
        self.rows
            .iter()
            .map(|r| r.iter().map(|h| h.phase).collect())
            .collect()
    }

    fn column(&self, harmonic: usize) -> Result<usize, SpectrumError> {
        if (1..=self.count).contains(&harmonic) {
            Ok(harmonic - 1)
        } else {
            Err(SpectrumError::NoSuchHarmonic {
                harmonic,
                count: self.count,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_phase_maps_into_the_half_open_interval() {
        assert_eq!(wrap_phase(PI), PI);
        assert_eq!(wrap_phase(-PI), PI);
        // 3π/2 ≡ −π/2; rem_euclid rounding: a few ulps of 2π
        assert!((wrap_phase(1.5 * PI) + 0.5 * PI).abs() <= 4.0 * f64::EPSILON * TAU);
        assert!((wrap_phase(-1.5 * PI) - 0.5 * PI).abs() <= 4.0 * f64::EPSILON * TAU);
        assert_eq!(wrap_phase(0.25), 0.25);
    }
}
