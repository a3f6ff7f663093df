//! The initial road ring of a scenario, with every check of a file profile done here (so
//! `check` rejects what `run` would).

use washboard_error::{Error, ScenarioError};
use washboard_road::import::ImportError;
use washboard_road::{HarmonicRoad, Ring};
use washboard_scenario::{ProfileSpec, Scenario};

/// The initial ring: sampled from the harmonic profile, or read from the CSV file and checked
/// against the scenario (a regular file of at most [`washboard_road::io::MAX_PROFILE_BYTES`], the sample count
/// `ring_wavelengths × samples_per_wavelength`, the span `ring_wavelengths × wavelength`, finite
/// values). Errors name `road.profile.path` in the CSV file, `road.profile.columns.x` or `.u`
/// for a picked column the file does not have, or the road field.
pub fn initial_ring(s: &Scenario) -> Result<Ring, Error> {
    initial_ring_with_warnings(s).map(|(ring, _)| ring)
}

/// The share of the ring's variance above which the seam of a non-periodic measured profile
/// is warned about (1 %: the sawtooth then shows in the band spectrum and the IRI).
pub const SEAM_WARNING_FRACTION: f64 = 0.01;

/// [`initial_ring`] with its warnings: the seam of a measured profile whose ends do not meet
/// (see [`washboard_road::JoinReport::warning`], above [`SEAM_WARNING_FRACTION`]).
pub fn initial_ring_with_warnings(s: &Scenario) -> Result<(Ring, Vec<String>), Error> {
    let ring = match &s.road.profile {
        ProfileSpec::Harmonic {
            wavelength,
            amplitude,
            phase,
        } => Ring::from_harmonic(
            &HarmonicRoad {
                amplitude: *amplitude,
                wavelength: *wavelength,
                phase: *phase,
            },
            s.road.ring_wavelengths,
            s.road.samples_per_wavelength,
        )
        .map_err(|e| Error::Invalid(ScenarioError::new("road", e.to_string()))),
        ProfileSpec::File {
            path,
            wavelength,
            unit,
            columns,
            ..
        } => {
            let bad = |message: String| Error::Scenario {
                file: path.clone(),
                source: ScenarioError::new("road.profile.path", message),
            };
            // Regular files only (a FIFO would block the read forever), of bounded size.
            let text = washboard_road::io::read_text(path).map_err(|e| bad(e.to_string()))?;
            let profile = washboard_road::import::parse_measured_columns(
                &text,
                path,
                columns.as_ref(),
                *unit,
            )
            .map_err(|e| match e {
                ImportError::Road(e) => bad(e.to_string()),
                // A pick the file does not have is the scenario's field that is wrong.
                ImportError::Column(e) => Error::Invalid(ScenarioError::new(
                    format!("road.profile.columns.{}", e.axis.name()),
                    format!("{} in {}", e.message, e.source.display()),
                )),
            })?;
            let (ring, seam) = Ring::from_measured(
                &profile,
                *wavelength,
                s.road.ring_wavelengths,
                s.road.samples_per_wavelength,
            )
            .map_err(|e| bad(e.to_string()))?;
            let warnings = seam
                .warning(SEAM_WARNING_FRACTION)
                .map(|w| format!("{}: {w}", path.display()));
            return Ok((ring, warnings.into_iter().collect()));
        }
        ProfileSpec::Iso8608 {
            road, wavelength, ..
        } => Ring::from_iso8608(
            road,
            *wavelength,
            s.road.ring_wavelengths,
            s.road.samples_per_wavelength,
        )
        .map_err(|e| Error::Invalid(ScenarioError::new("road.profile", e.to_string()))),
    };
    Ok((ring?, Vec::new()))
}
