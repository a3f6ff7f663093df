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
            // What the file holds is echoed as a short excerpt only (a scenario from someone
            // else may name any readable file).
            let road_error = |e: washboard_road::RoadError| match e {
                washboard_road::RoadError::Parse {
                    path,
                    line,
                    message,
                } => bad(format!("{}:{line}: {}", path.display(), excerpt(&message))),
                e => bad(e.to_string()),
            };
            let profile = washboard_road::import::parse_measured_columns(
                &text,
                path,
                columns.as_ref(),
                *unit,
            )
            .map_err(|e| match e {
                ImportError::Road(e) => road_error(e),
                // A pick the file does not have is the scenario's field that is wrong.
                ImportError::Column(e) => Error::Invalid(ScenarioError::new(
                    format!("road.profile.columns.{}", e.axis.name()),
                    format!("{} in {}", excerpt(&e.message), e.source.display()),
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
        ProfileSpec::Samples {
            x, u, wavelength, ..
        } => {
            return samples_ring(s, x, u, *wavelength);
        }
        ProfileSpec::Iso8608 {
            road, wavelength, ..
        } => iso8608_modes(
            road,
            s.road.ring_wavelengths * s.road.samples_per_wavelength,
            s.road.spacing(),
        )
        .and_then(|()| {
            Ring::from_iso8608(
                road,
                *wavelength,
                s.road.ring_wavelengths,
                s.road.samples_per_wavelength,
            )
            .map_err(|e| Error::Invalid(ScenarioError::new("road.profile", e.to_string())))
        }),
    };
    Ok((ring?, Vec::new()))
}

/// The ring of an inline profile (`road.profile.x`, `.u`, checked by the scenario: finite,
/// strictly increasing x, at least 4 points), resampled as a file profile is; a span that does not fit
/// the ring is an error naming `road.profile.x`, the seam warning names `road.profile`.
fn samples_ring(
    s: &Scenario,
    x: &[f64],
    u: &[f64],
    wavelength: f64,
) -> Result<(Ring, Vec<String>), Error> {
    let profile = washboard_road::import::MeasuredProfile {
        x: x.to_vec(),
        u: u.to_vec(),
        lines: (0..x.len()).collect(),
        source: std::path::PathBuf::from("road.profile"),
    };
    let (ring, seam) = Ring::from_measured(
        &profile,
        wavelength,
        s.road.ring_wavelengths,
        s.road.samples_per_wavelength,
    )
    .map_err(|e| {
        // The span against the ring: the positions are what is wrong (no file line to name).
        let message = match e {
            washboard_road::RoadError::Parse { message, .. } => message,
            e => e.to_string(),
        };
        Error::Invalid(ScenarioError::new("road.profile.x", message))
    })?;
    let warnings = seam
        .warning(SEAM_WARNING_FRACTION)
        .map(|w| format!("road.profile: {w}"));
    Ok((ring, warnings.into_iter().collect()))
}

/// An ISO 8608 road on a ring of `samples` × `spacing` [m] gives some ring mode
/// (m = 1 … N/2 − 1) a non-zero amplitude: else the band holds none (`road.profile.wavelengths`)
/// or the PSD is so small that every amplitude underflows to 0 (`road.profile.psd`).
fn iso8608_modes(
    road: &washboard_road::Iso8608Road,
    samples: usize,
    spacing: f64,
) -> Result<(), Error> {
    let length = samples as f64 * spacing;
    let modes = 1..samples / 2;
    if modes.clone().any(|m| road.mode_amplitude(m, length) > 0.0) {
        return Ok(());
    }
    if modes.clone().any(|m| road.in_band(m as f64 / length)) {
        return Err(Error::Invalid(ScenarioError::new(
            "road.profile.psd",
            format!(
                "G_d(n0) = {:e} m³ is so small that every ring mode's amplitude √(2 G_d(n)/L) underflows to 0: give a larger psd",
                road.gd_n0
            ),
        )));
    }
    let band = road
        .wavelengths
        .map_or(String::new(), |(lo, hi)| format!(" [{lo}, {hi}] m"));
    Err(Error::Invalid(ScenarioError::new(
        "road.profile.wavelengths",
        format!(
            "the band{band} holds no ring mode: the ring of {length} m has the wavelengths L/m = {} … {} m (m = 1 … N/2 − 1)",
            length,
            length / (samples / 2).saturating_sub(1).max(1) as f64
        ),
    )))
}

/// Characters of one quoted field (or a header name) of a profile file that an error echoes.
pub const EXCERPT_CHARS: usize = 80;

/// Characters of a whole message about a profile file's text (a longer one ends in `…`).
pub const MESSAGE_CHARS: usize = 160;

/// `message` with each quoted run cut to [`EXCERPT_CHARS`] characters and the whole to
/// [`MESSAGE_CHARS`], each cut marked `…`: what an error may echo of a file's text.
pub fn excerpt(message: &str) -> String {
    let mut out = Bounded::default();
    let (mut quoted, mut escaped, mut run) = (false, false, 0usize);
    for ch in message.chars() {
        if !quoted {
            quoted = ch == '"';
            run = 0;
            out.push(ch);
        } else if !escaped && ch == '"' {
            quoted = false;
            out.push(ch);
        } else {
            escaped = !escaped && ch == '\\';
            if run < EXCERPT_CHARS {
                out.push(ch);
            } else if run == EXCERPT_CHARS {
                out.push('…');
            }
            run += 1;
        }
    }
    out.text
}

/// A string that takes at most [`MESSAGE_CHARS`] characters, then one `…`.
#[derive(Default)]
struct Bounded {
    text: String,
    chars: usize,
}

impl Bounded {
    fn push(&mut self, ch: char) {
        if self.chars < MESSAGE_CHARS {
            self.text.push(ch);
        } else if self.chars == MESSAGE_CHARS {
            self.text.push('…');
        }
        self.chars += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_quoted_field_is_cut_to_the_excerpt() {
        let field = "A".repeat(300);
        let message = format!("f.csv:3: u = \"{field}\" is not a number: invalid float literal");
        let cut = excerpt(&message);
        assert_eq!(cut.matches('A').count(), EXCERPT_CHARS, "{cut}");
        assert!(
            cut.ends_with("…\" is not a number: invalid float literal"),
            "{cut}"
        );
    }

    #[test]
    fn short_messages_pass_unchanged_and_long_ones_end_in_an_ellipsis() {
        let m = r#"f.csv:2: x = "a\"b" is not a number"#;
        assert_eq!(excerpt(m), m);
        let cut = excerpt(&"word ".repeat(100));
        assert_eq!(cut.chars().count(), MESSAGE_CHARS + 1);
        assert!(cut.ends_with('…'));
    }
}
