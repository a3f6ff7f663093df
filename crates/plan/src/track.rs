//! The modes a multipass cascade follows (`study.track`), resolved once from the scenario, the
//! linear theory's most unstable mode and the initial road.
//!
//! Every mode is a harmonic j ≥ 1 of the base wavelength λ (`road.profile.wavelength`; the ring
//! length L on a random or measured road unless given), of wavelength λ/j [m]: the campaign
//! tracks harmonics 1..=`span` (FFT bins `j · ring_wavelengths`) and the cascade shows the
//! `harmonics` listed here.
//!
//! - `"harmonics"`: 1..=`study.harmonics`;
//! - `"unstable"`: the harmonic nearest the most unstable wavenumber of the short-wave report
//!   (FFT bin m: j = round(m / ring_wavelengths), at least 1), its neighbours j ± 1 (j − 1 ≥ 1),
//!   and the harmonic of the largest amplitude on the initial road (the first of equal ones); the
//!   outputs add the final road's dominant harmonic where it lies within the span. Without a
//!   short-wave report (no linear theory: the power law, or a gain that does not exist) it falls
//!   back to `"harmonics"` with a warning;
//! - wavelengths λ_i: j_i = round(λ/λ_i), at least 1 and at most the resolved N/(2 n_w) (nearest
//!   in wavenumber), each snap reported.

use crate::ShortWave;
use washboard_error::{Error, ScenarioError};
use washboard_road::Ring;
use washboard_scenario::track::TrackSpec;
use washboard_scenario::{Scenario, StudySpec};
use washboard_spectrum::Analyser;

/// Most harmonics a campaign tracks (the largest `study.harmonics`): the span of a resolved
/// track may not exceed it.
pub const SPAN_MAX: usize = 256;

/// A listed wavelength and the harmonic it was snapped to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snap {
    /// The wavelength asked for [m].
    pub requested: f64,
    /// The nearest harmonic j of the base wavelength.
    pub harmonic: usize,
    /// Its wavelength λ/j [m].
    pub wavelength: f64,
}

/// The resolved track of a multipass run.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// `"harmonics"`, `"unstable"` or `"wavelengths"`.
    pub kind: &'static str,
    /// The harmonics shown (1-based, ascending, each once).
    pub harmonics: Vec<usize>,
    /// The campaign tracks harmonics 1..=span (the largest of `harmonics`, or `study.harmonics`).
    pub span: usize,
    /// The most unstable harmonic (`"unstable"`).
    pub unstable: Option<usize>,
    /// The initial road's dominant harmonic (`"unstable"`).
    pub dominant: Option<usize>,
    /// Each listed wavelength's snap (a list).
    pub snaps: Vec<Snap>,
    /// Why `"unstable"` fell back to the harmonics, if it did (a warning).
    pub fallback: Option<String>,
}

impl Track {
    /// Harmonics 1..=`harmonics` (`"harmonics"`), with the reason where it is a fallback.
    pub fn all(harmonics: usize, fallback: Option<String>) -> Self {
        Self {
            kind: "harmonics",
            harmonics: (1..=harmonics).collect(),
            span: harmonics,
            unstable: None,
            dominant: None,
            snaps: Vec::new(),
            fallback,
        }
    }

    /// The track of the multipass study of `s` on the initial road `ring`, with the short-wave
    /// report where there is one.
    ///
    /// # Errors
    /// A span above [`SPAN_MAX`] (naming `study.track`); a road the analyser cannot read.
    pub fn resolve(
        s: &Scenario,
        short_wave: Option<&ShortWave>,
        ring: &Ring,
    ) -> Result<Self, Error> {
        let StudySpec::Multipass {
            harmonics, track, ..
        } = &s.study
        else {
            return Err(invalid("study.type", "not a multipass study".into()));
        };
        let n_w = ring.ring_wavelengths();
        let resolved = ring.len() / (2 * n_w);
        let all = |fallback| Self::all(*harmonics, fallback);
        let mut out = match track {
            TrackSpec::Harmonics => return Ok(all(None)),
            TrackSpec::Unstable => {
                let Some(sw) = short_wave else {
                    return Ok(all(Some(format!(
                        "study.track = \"unstable\" needs the linear theory's most unstable mode, which this run has none of (see the short-wave warning): the cascade tracks harmonics 1..={harmonics} of the base wavelength instead"
                    ))));
                };
                let j = nearest(sw.bin as f64 / n_w as f64, resolved);
                let dominant = dominant_harmonic(ring, resolved)?;
                let mut list = vec![j, j + 1, dominant];
                if j > 1 {
                    list.push(j - 1);
                }
                list.retain(|&h| h <= resolved);
                Self {
                    kind: "unstable",
                    harmonics: list,
                    span: 0,
                    unstable: Some(j),
                    dominant: Some(dominant),
                    snaps: Vec::new(),
                    fallback: None,
                }
            }
            TrackSpec::Wavelengths(list) => {
                let base = ring.wavelength();
                let snaps: Vec<Snap> = list
                    .iter()
                    .map(|&w| {
                        let j = nearest(base / w, resolved);
                        Snap {
                            requested: w,
                            harmonic: j,
                            wavelength: base / j as f64,
                        }
                    })
                    .collect();
                Self {
                    kind: "wavelengths",
                    harmonics: snaps.iter().map(|s| s.harmonic).collect(),
                    span: 0,
                    unstable: None,
                    dominant: None,
                    snaps,
                    fallback: None,
                }
            }
        };
        out.harmonics.sort_unstable();
        out.harmonics.dedup();
        out.span = out.harmonics.last().copied().unwrap_or(1);
        if out.span > SPAN_MAX {
            return Err(invalid(
                "study.track",
                format!(
                    "tracking harmonic {} (λ = {} m) needs the campaign to track harmonics 1..={}, above the {SPAN_MAX} a run tracks; track longer wavelengths (a list in m), or \"harmonics\"",
                    out.span,
                    ring.wavelength() / out.span as f64,
                    out.span
                ),
            ));
        }
        Ok(out)
    }

    /// The shown harmonics plus `extra` (e.g. the final road's dominant harmonic) where it lies
    /// within the span and is not shown yet (ascending).
    pub fn with(&self, extra: Option<usize>) -> Vec<usize> {
        let mut list = self.harmonics.clone();
        if let Some(j) = extra.filter(|&j| (1..=self.span).contains(&j)) {
            list.push(j);
            list.sort_unstable();
            list.dedup();
        }
        list
    }
}

/// The harmonic nearest `ratio` = (base wavenumber multiple), within 1..=`resolved`.
fn nearest(ratio: f64, resolved: usize) -> usize {
    (ratio.round() as usize).clamp(1, resolved.max(1))
}

/// The harmonic of the largest amplitude of the road `ring` among 1..=`resolved` (the first of
/// equal ones).
fn dominant_harmonic(ring: &Ring, resolved: usize) -> Result<usize, Error> {
    let analysis = Analyser::new(ring.len(), ring.ring_wavelengths())
        .and_then(|mut a| a.analyse(ring.samples(), resolved))
        .map_err(|e| invalid("road", e.to_string()))?;
    let mut best = (f64::NEG_INFINITY, 1);
    for (i, h) in analysis.harmonics.iter().enumerate() {
        if h.amplitude > best.0 {
            best = (h.amplitude, i + 1);
        }
    }
    Ok(best.1)
}

fn invalid(path: &str, message: String) -> Error {
    Error::Invalid(ScenarioError::new(path, message))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// A 10 m ring of 0.1 m samples (base λ = L = 10 m) with a road that is harmonic 3 of it.
    fn scenario(track: serde_json::Value) -> (Scenario, Ring) {
        let s = washboard_scenario::from_value(
            json!({
                "vehicle": { "type": "quarter_car", "mass": 1.0,
                             "suspension": { "stiffness": 1.0, "damping": 0.2 } },
                "road": { "profile": { "type": "iso8608", "class": "A", "seed": 1 },
                          "length": 10.0, "spacing": 0.1 },
                "speed": 1.0,
                "study": { "type": "multipass", "vehicles": 1, "harmonics": 4, "track": track }
            }),
            "t",
        )
        .unwrap();
        let samples: Vec<f64> = (0..100)
            .map(|i| (std::f64::consts::TAU * 3.0 * i as f64 / 100.0).cos())
            .collect();
        let ring = Ring::from_samples(10.0, 1, samples).unwrap();
        (s, ring)
    }

    fn report(bin: usize) -> ShortWave {
        ShortWave {
            max_growth_factor: 1.1,
            wavenumber: std::f64::consts::TAU * bin as f64 / 10.0,
            bin,
            at_nyquist: false,
            base_growth_factor: 1.0,
        }
    }

    #[test]
    fn unstable_shows_the_mode_its_neighbours_and_the_dominant_one() {
        let (s, ring) = scenario(json!("unstable"));
        let t = Track::resolve(&s, Some(&report(20)), &ring).unwrap();
        assert_eq!(t.harmonics, vec![3, 19, 20, 21]);
        assert_eq!((t.span, t.unstable, t.dominant), (21, Some(20), Some(3)));
        // at the ring's longest mode it has no neighbour below
        let t = Track::resolve(&s, Some(&report(1)), &ring).unwrap();
        assert_eq!(t.harmonics, vec![1, 2, 3]);
    }

    #[test]
    fn unstable_without_a_short_wave_report_falls_back_with_a_warning() {
        let (s, ring) = scenario(json!("unstable"));
        let t = Track::resolve(&s, None, &ring).unwrap();
        assert_eq!(
            (t.kind, t.span, t.harmonics.clone()),
            ("harmonics", 4, vec![1, 2, 3, 4])
        );
        assert!(t.fallback.unwrap().contains("study.track"));
    }

    #[test]
    fn a_span_beyond_the_limit_names_the_field() {
        // 1000 samples: harmonic 300 (λ = 0.0333 m) is resolved but beyond SPAN_MAX
        let (s, _) = scenario(json!("unstable"));
        let ring = Ring::from_samples(10.0, 1, vec![0.0; 1000]).unwrap();
        let e = Track::resolve(&s, Some(&report(300)), &ring).unwrap_err();
        assert!(e.to_string().contains("study.track"), "{e}");
    }
}
