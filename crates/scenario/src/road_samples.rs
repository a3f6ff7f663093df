//! `road.profile` of type `samples`: a measured profile given inline as two lists, positions
//! `x` and elevations `u` (e.g. NumPy arrays from Python), read as a `file` profile's columns
//! are: strictly increasing x, at least 4 points, resampled onto the ring as one period.

use serde::Deserialize;
use serde_json::Value;
use washboard_error::ScenarioError;
use washboard_road::ColumnUnits;

use crate::ProfileSpec;
use crate::parse::{finite, parse_at, positive};

/// The fewest points a profile may have (as a file profile's).
const MIN_POINTS: usize = 4;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSamples {
    x: Vec<f64>,
    u: Vec<f64>,
    wavelength: Option<f64>,
    amplitude: Option<f64>,
    unit: Option<Value>,
}

/// Parses `rest` (the profile without its `type`) of a `samples` profile; `ring_length` is
/// `road.length` where the ring is sized by it. Errors name `road.profile.x[i]`/`.u[i]` for a
/// value that is not a finite number or an x that does not increase, `road.profile.u` for
/// lists of different lengths, `road.profile.x` for too few points.
pub(super) fn samples(rest: Value, ring_length: Option<f64>) -> Result<ProfileSpec, ScenarioError> {
    let raw: RawSamples = parse_at(rest, "road.profile")?;
    let wavelength = super::road::base_wavelength(raw.wavelength, ring_length)?;
    if let Some(a) = raw.amplitude {
        positive("road.profile.amplitude", a)?;
    }
    let unit: ColumnUnits = super::road::file_units(raw.unit)?;
    check_points(&raw.x, &raw.u)?;
    let (sx, su) = (unit.x.metres(), unit.u.metres());
    Ok(ProfileSpec::Samples {
        x: raw.x.iter().map(|x| x * sx).collect(),
        u: raw.u.iter().map(|u| u * su).collect(),
        wavelength,
        amplitude: raw.amplitude,
    })
}

/// Finite values, equal lengths, at least [`MIN_POINTS`], strictly increasing x.
fn check_points(x: &[f64], u: &[f64]) -> Result<(), ScenarioError> {
    for (i, v) in x.iter().enumerate() {
        finite(&format!("road.profile.x[{i}]"), *v)?;
    }
    for (i, v) in u.iter().enumerate() {
        finite(&format!("road.profile.u[{i}]"), *v)?;
    }
    if x.len() != u.len() {
        return Err(ScenarioError::new(
            "road.profile.u",
            format!(
                "has {} values, road.profile.x has {}: one elevation per position",
                u.len(),
                x.len()
            ),
        ));
    }
    if x.len() < MIN_POINTS {
        return Err(ScenarioError::new(
            "road.profile.x",
            format!(
                "a profile needs at least {MIN_POINTS} points, found {}",
                x.len()
            ),
        ));
    }
    if let Some(i) = (1..x.len()).find(|&i| x[i] <= x[i - 1]) {
        return Err(ScenarioError::new(
            format!("road.profile.x[{i}]"),
            format!("x = {} must increase (x[{}] = {})", x[i], i - 1, x[i - 1]),
        ));
    }
    Ok(())
}
