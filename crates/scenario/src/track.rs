//! `study.track`: which of the road's modes a multipass run follows in its cascade
//! (`cascade.csv`, `cascade.svg`, the summary's `harmonics` block).
//!
//! - `"harmonics"`: harmonics j = 1..H (`study.harmonics`) of the base wavelength λ, each of
//!   wavelength λ/j (the default on a harmonic road);
//! - `"unstable"`: the linear theory's most unstable mode, its two neighbours and the dominant
//!   mode of the road (the default on random and measured roads, where the base wavelength is
//!   the ring length and harmonic j the ring mode L/j);
//! - a list of wavelengths [m], each snapped to the nearest harmonic of the base wavelength.
//!
//! Here the value is read and checked against the ring (no physics); the plan resolves the
//! modes (`washboard_plan::track`).

use super::{ProfileSpec, RoadSpec};
use serde_json::Value;
use washboard_error::ScenarioError;

/// What a multipass run tracks (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub enum TrackSpec {
    /// Harmonics 1..=`study.harmonics` of the base wavelength.
    Harmonics,
    /// The most unstable mode, its neighbours and the dominant mode.
    Unstable,
    /// These wavelengths [m] (each finite, > 0, at most the ring length and at least two
    /// sample spacings), each snapped to the nearest harmonic of the base wavelength.
    Wavelengths(Vec<f64>),
}

impl TrackSpec {
    /// The default on `road`: `Harmonics` on a harmonic road, `Unstable` on a random or
    /// measured one.
    pub fn default_for(road: &RoadSpec) -> Self {
        match road.profile {
            ProfileSpec::Harmonic { .. } => TrackSpec::Harmonics,
            ProfileSpec::File { .. }
            | ProfileSpec::Samples { .. }
            | ProfileSpec::Iso8608 { .. } => TrackSpec::Unstable,
        }
    }

    /// The value as written in a scenario (`"harmonics"`, `"unstable"` or the list).
    pub fn to_json(&self) -> Value {
        match self {
            TrackSpec::Harmonics => Value::from("harmonics"),
            TrackSpec::Unstable => Value::from("unstable"),
            TrackSpec::Wavelengths(w) => Value::from(w.clone()),
        }
    }
}

const PATH: &str = "study.track";

/// Reads `study.track` (`None`: the road's default, [`TrackSpec::default_for`]) and checks each
/// wavelength against the ring of `road`.
pub fn parse(value: Option<Value>, road: &RoadSpec) -> Result<TrackSpec, ScenarioError> {
    let Some(value) = value else {
        return Ok(TrackSpec::default_for(road));
    };
    match value {
        Value::String(s) if s == "harmonics" => Ok(TrackSpec::Harmonics),
        Value::String(s) if s == "unstable" => Ok(TrackSpec::Unstable),
        Value::Array(items) if items.is_empty() => Err(ScenarioError::new(
            PATH,
            "an empty list tracks nothing: give at least one wavelength [m], or \"harmonics\" or \"unstable\"",
        )),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .map(|(i, v)| wavelength(&format!("{PATH}[{i}]"), v, road))
            .collect::<Result<Vec<_>, _>>()
            .map(TrackSpec::Wavelengths),
        other => Err(ScenarioError::new(
            PATH,
            format!(
                "must be \"harmonics\", \"unstable\" or a list of wavelengths [m], got {other}"
            ),
        )),
    }
}

/// One listed wavelength [m]: a finite number > 0, no longer than the ring, no shorter than two
/// sample spacings (the shortest wave the samples hold).
fn wavelength(path: &str, value: &Value, road: &RoadSpec) -> Result<f64, ScenarioError> {
    let Some(w) = value.as_f64() else {
        return Err(ScenarioError::new(
            path,
            format!("must be a wavelength in m (a number), got {value}"),
        ));
    };
    if !w.is_finite() || w <= 0.0 {
        return Err(ScenarioError::new(
            path,
            format!("must be a finite wavelength > 0 [m], got {w}"),
        ));
    }
    let ring = road.profile.wavelength() * road.ring_wavelengths as f64;
    if w > ring {
        return Err(ScenarioError::new(
            path,
            format!(
                "{w} m is longer than the ring ({ring} m): the ring holds no such mode; lengthen the ring (road.length) or track a shorter wavelength"
            ),
        ));
    }
    let shortest = 2.0 * road.spacing();
    if w < shortest {
        return Err(ScenarioError::new(
            path,
            format!(
                "{w} m is shorter than two samples ({shortest} m, the Nyquist wavelength): the samples hold no such mode"
            ),
        ));
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn ring() -> RoadSpec {
        // a 10 m ring of 1 m waves sampled every 0.1 m
        RoadSpec {
            profile: ProfileSpec::Harmonic {
                wavelength: 1.0,
                amplitude: 1.0,
                phase: 0.0,
            },
            ring_wavelengths: 10,
            samples_per_wavelength: 10,
        }
    }

    fn error(v: Value) -> ScenarioError {
        parse(Some(v), &ring()).unwrap_err()
    }

    #[test]
    fn names_and_lists_are_read() {
        assert_eq!(parse(None, &ring()).unwrap(), TrackSpec::Harmonics);
        assert_eq!(
            parse(Some(json!("unstable")), &ring()).unwrap(),
            TrackSpec::Unstable
        );
        // the bounds themselves are allowed: the ring length and two samples
        assert_eq!(
            parse(Some(json!([10.0, 0.2, 2.5])), &ring()).unwrap(),
            TrackSpec::Wavelengths(vec![10.0, 0.2, 2.5])
        );
    }

    #[test]
    fn bad_values_name_the_field_or_the_element() {
        assert_eq!(error(json!("modes")).path, "study.track");
        assert_eq!(error(json!([])).path, "study.track");
        assert_eq!(error(json!(3)).path, "study.track");
        assert_eq!(error(json!([1.0, 0.0])).path, "study.track[1]");
        assert_eq!(error(json!([-2.0])).path, "study.track[0]");
        assert_eq!(error(json!([1.0, "x"])).path, "study.track[1]");
        let long = error(json!([1.0, 2.0, 10.5]));
        assert_eq!(long.path, "study.track[2]");
        assert!(
            long.message.contains("longer than the ring (10 m)"),
            "{long}"
        );
        let short = error(json!([0.19]));
        assert_eq!(short.path, "study.track[0]");
        assert!(
            short.message.contains("shorter than two samples"),
            "{short}"
        );
    }
}
