//! The `road` block: the ring's size (one of two pairs) and the initial profile.
//!
//! The ring is given either as `ring_wavelengths` n_w × `samples_per_wavelength` n of the base
//! wavelength λ (`L = n_w·λ`, `Δx = λ/n`), or as `length` L [m] and `spacing` Δx [m] — one pair,
//! never both. With `length`/`spacing`, `L/Δx` must be a whole number N of samples, the base
//! wavelength λ (`road.profile.wavelength`) defaults to L, and `L/λ` and `N/(L/λ)` must be whole
//! numbers too.
//!
//! **Base wavelength of a random or measured road.** Harmonic tracking follows the harmonics
//! `j = 1 … H` of λ (FFT bins `j·n_w`). For an `iso8608` or `file` road the default λ = L makes
//! every ring mode a harmonic: harmonic j is the wave of length L/j, so the H longest waves on the
//! ring are tracked and nothing is skipped between them. A shorter λ (a divisor of L) tracks its
//! multiples only. An `iso8608` band must contain λ, or the tracked base would start at zero.

use super::{
    ProfileSpec, RoadSpec, count, finite, join, parse_at, positive, split_tag, unknown_kind,
};
use serde::Deserialize;
use serde_json::Value;
use washboard_error::ScenarioError;
use washboard_road::iso8608::{Amplitudes, DEFAULT_WAVINESS};
use washboard_road::{Column, ColumnUnits, Columns, Iso8608Road, LengthUnit, RoughnessClass};

/// The `road` block as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRoad {
    pub(super) profile: Value,
    ring_wavelengths: Option<usize>,
    samples_per_wavelength: Option<usize>,
    length: Option<f64>,
    spacing: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHarmonic {
    wavelength: f64,
    amplitude: f64,
    #[serde(default)]
    phase: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFileProfile {
    path: std::path::PathBuf,
    wavelength: Option<f64>,
    amplitude: Option<f64>,
    unit: Option<Value>,
    columns: Option<Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIso8608 {
    class: Option<String>,
    psd: Option<f64>,
    waviness: Option<f64>,
    seed: u64,
    wavelengths: Option<[f64; 2]>,
    wavelength: Option<f64>,
    amplitudes: Option<String>,
}

/// The ring's size as given.
#[derive(Debug, Clone, Copy)]
pub(super) enum Geometry {
    /// `ring_wavelengths` × `samples_per_wavelength` of the profile's wavelength.
    Wavelengths {
        ring_wavelengths: usize,
        samples_per_wavelength: usize,
    },
    /// `length` [m] and `spacing` [m]: `samples` = length/spacing.
    Length { length: f64, samples: usize },
}

/// Checks which pair sizes the ring, and the pair's values.
pub(super) fn ring_geometry(raw: &RawRoad) -> Result<Geometry, ScenarioError> {
    let by_wavelengths = raw.ring_wavelengths.is_some() || raw.samples_per_wavelength.is_some();
    let by_length = raw.length.is_some() || raw.spacing.is_some();
    let both = "give either road.length and road.spacing or road.ring_wavelengths and road.samples_per_wavelength, not both";
    match (by_wavelengths, by_length) {
        (true, true) => {
            let field = if raw.length.is_some() {
                "road.length"
            } else {
                "road.spacing"
            };
            Err(ScenarioError::new(field, both))
        }
        (false, false) => Err(ScenarioError::new(
            "road.ring_wavelengths",
            "missing field (or give road.length and road.spacing)",
        )),
        (true, false) => {
            let ring_wavelengths = raw
                .ring_wavelengths
                .ok_or_else(|| ScenarioError::new("road.ring_wavelengths", "missing field"))?;
            let samples_per_wavelength = raw.samples_per_wavelength.ok_or_else(|| {
                ScenarioError::new("road.samples_per_wavelength", "missing field")
            })?;
            count("road.ring_wavelengths", ring_wavelengths, 1, 4096)?;
            count(
                "road.samples_per_wavelength",
                samples_per_wavelength,
                4,
                1 << 20,
            )?;
            count(
                "road.samples_per_wavelength",
                samples_per_wavelength * ring_wavelengths,
                4,
                1 << 24,
            )
            .map_err(|e| ScenarioError::new(e.path, format!("ring too large: {}", e.message)))?;
            Ok(Geometry::Wavelengths {
                ring_wavelengths,
                samples_per_wavelength,
            })
        }
        (false, true) => {
            let length = raw
                .length
                .ok_or_else(|| ScenarioError::new("road.length", "missing field"))?;
            let spacing = raw
                .spacing
                .ok_or_else(|| ScenarioError::new("road.spacing", "missing field"))?;
            positive("road.length", length)?;
            positive("road.spacing", spacing)?;
            let samples = whole(
                "road.spacing",
                length / spacing,
                "road.length / road.spacing",
            )?;
            count("road.spacing", samples, 4, 1 << 24).map_err(|e| {
                ScenarioError::new(e.path, format!("samples on the ring: {}", e.message))
            })?;
            Ok(Geometry::Length { length, samples })
        }
    }
}

/// `value` as a whole number, to the rounding of decimal input (1e-9 relative).
fn whole(path: &str, value: f64, what: &str) -> Result<usize, ScenarioError> {
    let rounded = value.round();
    if !(value.is_finite() && rounded >= 1.0 && (value - rounded).abs() <= 1e-9 * rounded) {
        return Err(ScenarioError::new(
            path,
            format!("{what} = {value} must be a whole number"),
        ));
    }
    Ok(rounded as usize)
}

/// The road block: the profile on the ring that `geometry` sizes.
pub(super) fn road_spec(
    profile_value: Value,
    geometry: Geometry,
) -> Result<RoadSpec, ScenarioError> {
    let ring_length = match geometry {
        Geometry::Length { length, .. } => Some(length),
        Geometry::Wavelengths { .. } => None,
    };
    let profile = profile(profile_value, ring_length)?;
    let wavelength = profile.wavelength();
    let (ring_wavelengths, samples_per_wavelength) = match geometry {
        Geometry::Wavelengths {
            ring_wavelengths,
            samples_per_wavelength,
        } => (ring_wavelengths, samples_per_wavelength),
        Geometry::Length { length, samples } => {
            let n_w = whole(
                "road.profile.wavelength",
                length / wavelength,
                "road.length / road.profile.wavelength",
            )?;
            count("road.length", n_w, 1, 4096).map_err(|e| {
                ScenarioError::new(
                    e.path,
                    format!("base wavelengths on the ring: {}", e.message),
                )
            })?;
            if samples % n_w != 0 {
                return Err(ScenarioError::new(
                    "road.spacing",
                    format!(
                        "{samples} samples are not a whole number per base wavelength ({n_w} on the ring)"
                    ),
                ));
            }
            let per = samples / n_w;
            count("road.spacing", per, 4, 1 << 20).map_err(|e| {
                ScenarioError::new(
                    e.path,
                    format!("samples per base wavelength: {}", e.message),
                )
            })?;
            (n_w, per)
        }
    };
    let spec = RoadSpec {
        profile,
        ring_wavelengths,
        samples_per_wavelength,
    };
    if let ProfileSpec::Iso8608 { road, .. } = &spec.profile {
        band_holds_modes(road, &spec)?;
    }
    Ok(spec)
}

/// An ISO 8608 band must hold the base wavelength and at least one ring mode.
fn band_holds_modes(road: &Iso8608Road, spec: &RoadSpec) -> Result<(), ScenarioError> {
    let Some((lo, hi)) = road.wavelengths else {
        return Ok(());
    };
    let (n, length) = (spec.samples(), spec.spacing() * spec.samples() as f64);
    let wavelength = spec.profile.wavelength();
    if !road.in_band(1.0 / wavelength) {
        return Err(ScenarioError::new(
            "road.profile.wavelength",
            format!(
                "the tracked base wavelength {wavelength} m lies outside road.profile.wavelengths [{lo}, {hi}]: its amplitude would be 0; give road.profile.wavelength inside the band"
            ),
        ));
    }
    if !(1..n.div_ceil(2)).any(|m| road.in_band(m as f64 / length)) {
        return Err(ScenarioError::new(
            "road.profile.wavelengths",
            format!(
                "[{lo}, {hi}] holds none of the ring's wavelengths {length}/m m, m = 1 … N/2 − 1"
            ),
        ));
    }
    Ok(())
}

/// The base wavelength: given, or the ring length where the ring is sized by `road.length`.
pub(super) fn base_wavelength(
    given: Option<f64>,
    ring_length: Option<f64>,
) -> Result<f64, ScenarioError> {
    match (given, ring_length) {
        (Some(w), _) => {
            positive("road.profile.wavelength", w)?;
            Ok(w)
        }
        (None, Some(length)) => Ok(length),
        (None, None) => Err(ScenarioError::new(
            "road.profile.wavelength",
            "missing field: the ring holds road.ring_wavelengths of it (or size the ring by road.length and road.spacing, and it defaults to road.length)",
        )),
    }
}

/// `road.profile`; `ring_length` is `road.length` where the ring is sized by it.
pub(super) fn profile(
    value: Value,
    ring_length: Option<f64>,
) -> Result<ProfileSpec, ScenarioError> {
    let path = "road.profile";
    let (kind, rest) = split_tag(value, path, "type")?;
    match kind.as_str() {
        "harmonic" => {
            let raw: RawHarmonic = parse_at(rest, path)?;
            positive("road.profile.wavelength", raw.wavelength)?;
            positive("road.profile.amplitude", raw.amplitude)?;
            finite("road.profile.phase", raw.phase)?;
            Ok(ProfileSpec::Harmonic {
                wavelength: raw.wavelength,
                amplitude: raw.amplitude,
                phase: raw.phase,
            })
        }
        "file" => {
            let raw: RawFileProfile = parse_at(rest, path)?;
            let wavelength = base_wavelength(raw.wavelength, ring_length)?;
            if let Some(a) = raw.amplitude {
                positive("road.profile.amplitude", a)?;
            }
            let unit = file_units(raw.unit)?;
            let columns = raw.columns.map(file_columns).transpose()?;
            Ok(ProfileSpec::File {
                path: raw.path,
                wavelength,
                amplitude: raw.amplitude,
                unit,
                columns,
            })
        }
        "samples" => super::road_samples::samples(rest, ring_length),
        "iso8608" => {
            let raw: RawIso8608 = parse_at(rest, path)?;
            let (gd_n0, class) = match (raw.class.as_deref(), raw.psd) {
                (Some(_), Some(_)) => {
                    return Err(ScenarioError::new(
                        "road.profile.psd",
                        "give either road.profile.class or road.profile.psd, not both",
                    ));
                }
                (None, None) => {
                    return Err(ScenarioError::new(
                        "road.profile.class",
                        "missing field: an ISO 8608 class \"A\" … \"H\" (or give road.profile.psd, G_d(n0) in m³)",
                    ));
                }
                (Some(letter), None) => {
                    let class = RoughnessClass::from_letter(letter)
                        .filter(|_| letter.trim().len() == 1)
                        .ok_or_else(|| {
                            ScenarioError::new(
                                "road.profile.class",
                                format!("must be one of \"A\" … \"H\", got \"{letter}\""),
                            )
                        })?;
                    (class.gd_n0(), Some(class))
                }
                (None, Some(psd)) => {
                    positive("road.profile.psd", psd)?;
                    (psd, None)
                }
            };
            let waviness = raw.waviness.unwrap_or(DEFAULT_WAVINESS);
            finite("road.profile.waviness", waviness)?;
            let wavelengths = match raw.wavelengths {
                None => None,
                Some([lo, hi]) => {
                    // The element that breaks the order is named: λ_min first, then λ_max.
                    let field = if lo.is_finite() && lo > 0.0 {
                        "road.profile.wavelengths[1]"
                    } else {
                        "road.profile.wavelengths[0]"
                    };
                    if !(lo.is_finite() && lo > 0.0 && hi.is_finite() && hi > lo) {
                        return Err(ScenarioError::new(
                            field,
                            format!(
                                "must be [λ_min, λ_max] with 0 < λ_min < λ_max, got [{lo}, {hi}]"
                            ),
                        ));
                    }
                    Some((lo, hi))
                }
            };
            let amplitudes = match raw.amplitudes.as_deref() {
                None | Some("fixed") => Amplitudes::Fixed,
                Some("rayleigh") => Amplitudes::Rayleigh,
                Some(other) => {
                    return Err(unknown_kind(
                        path,
                        "amplitudes",
                        other,
                        &["fixed", "rayleigh"],
                    ));
                }
            };
            let wavelength = base_wavelength(raw.wavelength, ring_length)?;
            Ok(ProfileSpec::Iso8608 {
                road: Iso8608Road {
                    gd_n0,
                    waviness,
                    seed: raw.seed,
                    wavelengths,
                    amplitudes,
                },
                class,
                wavelength,
            })
        }
        other => Err(unknown_kind(
            path,
            "type",
            other,
            &["harmonic", "file", "samples", "iso8608"],
        )),
    }
}

/// One unit symbol at `path`: `"m"` or `"mm"`.
fn unit_symbol(path: &str, value: &Value) -> Result<LengthUnit, ScenarioError> {
    value
        .as_str()
        .and_then(LengthUnit::from_symbol)
        .ok_or_else(|| ScenarioError::new(path, format!("must be \"m\" or \"mm\", got {value}")))
}

/// `road.profile.unit` of a file profile: one symbol for both columns (default `"m"`), or
/// `{"x": …, "u": …}`, each `"m"` (default) or `"mm"`.
pub(super) fn file_units(value: Option<Value>) -> Result<ColumnUnits, ScenarioError> {
    let path = "road.profile.unit";
    match value {
        None => Ok(ColumnUnits::default()),
        Some(Value::Object(map)) => {
            let mut units = ColumnUnits::default();
            for (key, v) in &map {
                let at = join(path, key);
                match key.as_str() {
                    "x" => units.x = unit_symbol(&at, v)?,
                    "u" => units.u = unit_symbol(&at, v)?,
                    _ => {
                        return Err(ScenarioError::new(
                            at,
                            "unknown field, expected `x` or `u` (the unit of that column)",
                        ));
                    }
                }
            }
            Ok(units)
        }
        Some(v @ Value::String(_)) => unit_symbol(path, &v).map(ColumnUnits::both),
        Some(other) => Err(ScenarioError::new(
            path,
            format!(
                "must be \"m\" or \"mm\" (both columns) or {{\"x\": unit, \"u\": unit}}, got {other}"
            ),
        )),
    }
}

/// `road.profile.columns` of a file profile: `{"x": column, "u": column}`, each a 0-based index
/// or a header name (defaults: x the first column, u the second).
fn file_columns(value: Value) -> Result<Columns, ScenarioError> {
    let path = "road.profile.columns";
    let Value::Object(map) = value else {
        return Err(ScenarioError::new(
            path,
            format!("must be an object {{\"x\": column, \"u\": column}}, got {value}"),
        ));
    };
    let mut columns = Columns::default();
    for (key, v) in map {
        let at = join(path, &key);
        if key != "x" && key != "u" {
            return Err(ScenarioError::new(
                at,
                "unknown field, expected `x` or `u` (the column of that quantity)",
            ));
        }
        let column = match &v {
            Value::Number(n) if n.as_u64().is_some() => {
                let i = n.as_u64().unwrap_or_default();
                Column::Index(usize::try_from(i).map_err(|_| {
                    ScenarioError::new(&at, format!("column index {i} is too large"))
                })?)
            }
            Value::String(name)
                if !name.is_empty()
                    && !name.contains(|c: char| c == ',' || c == ';' || c.is_whitespace()) =>
            {
                Column::Name(name.clone())
            }
            Value::String(name) => {
                return Err(ScenarioError::new(
                    at,
                    format!(
                        "{name:?} cannot be a header name: the header is split at `,`, `;` and blanks like the data lines"
                    ),
                ));
            }
            _ => {
                return Err(ScenarioError::new(
                    at,
                    format!("must be a 0-based column index or a header name, got {v}"),
                ));
            }
        };
        if key == "x" {
            columns.x = column;
        } else {
            columns.u = column;
        }
    }
    Ok(columns)
}
