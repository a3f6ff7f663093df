//! The run identity: a canonical digest of what a scenario means.
//!
//! The validated scenario is written as canonical JSON — every field (defaults filled in),
//! object keys sorted, numbers in their shortest round-trip form, no whitespace — and hashed
//! with SHA-256. Free text (`name`, `description`) does not enter; a file road enters by the
//! digest of its samples (not its path, so a moved folder keeps its identity). A release that
//! adds a field with a default that keeps the old meaning must leave it out of the canonical
//! form while it has that default, so old digests stay valid.

use super::digest::sha256_hex;
use serde_json::{Value, json};
use washboard_scenario::{
    DEFAULT_APPROACH_LAPS, DeformationSpec, MapGroup, MapQuantity, PassageChoice, ProfileSpec,
    QuarterGroup, Scenario, SolverMethod, StudySpec, VehicleSpec,
};
use washboard_vehicle::{ContactLaw, Suspension, Wheel};

fn suspension(s: &Suspension) -> Value {
    json!({
        "stiffness": s.stiffness, "damping": s.damping, "bilinear": s.bilinear,
        "friction": s.friction, "cubic_stiffness": s.cubic_stiffness,
    })
}

fn wheel(w: &Wheel) -> Value {
    json!({ "mass": w.mass, "tyre": { "stiffness": w.tyre.stiffness, "damping": w.tyre.damping } })
}

fn map_group(g: MapGroup) -> &'static str {
    washboard_scenario::groups::key(g)
}

fn quarter_group(g: QuarterGroup) -> &'static str {
    match g {
        QuarterGroup::Eta => "eta",
        QuarterGroup::Beta => "beta",
        QuarterGroup::Zeta => "zeta",
        QuarterGroup::R => "r",
    }
}

/// The scenario's meaning as canonical JSON (see the module docs); `ring` is the resolved
/// initial road for a file profile (its samples' digest stands for the file).
pub fn canonical(s: &Scenario, ring: Option<&[f64]>) -> Value {
    let (vehicle, profile, deformation, solver, study) = (
        vehicle_value(s),
        profile_value(s, ring),
        deformation_value(s),
        solver_value(s),
        study_value(s),
    );
    let mut out = json!({
        "vehicle": vehicle,
        "road": { "profile": profile, "ring_wavelengths": s.road.ring_wavelengths,
                  "samples_per_wavelength": s.road.samples_per_wavelength },
        "speed": s.speed,
        "deformation": deformation,
        "gravity": s.gravity,
        "solver": solver,
        "study": study,
    });
    if let (Some(t), Value::Object(map)) = (&s.traffic, &mut out) {
        // The classes replace the top-level vehicle and speed (which hold the first class).
        map.remove("vehicle");
        map.remove("speed");
        map.insert("traffic".into(), traffic(s, t));
    }
    out
}

/// The vehicle's canonical form (bilateral contact named, the unilateral default left out).
fn vehicle_value(s: &Scenario) -> Value {
    let mut vehicle = match &s.vehicle {
        VehicleSpec::QuarterCar {
            car,
            contact_length,
            wheel: w,
            rigid_wheel,
            ..
        } => {
            let mut v = json!({
                "type": "quarter_car", "mass": car.mass, "suspension": suspension(&car.suspension),
                "contact_length": contact_length,
            });
            if let Some(w) = w {
                v["wheel"] = wheel(w);
            }
            // Left out for the patch (the default), so earlier digests stay as they were.
            if let Some(radius) = rigid_wheel {
                v["contact_model"] = json!("rigid_wheel");
                v["wheel"]["radius"] = json!(radius);
            }
            v
        }
        VehicleSpec::HalfCar {
            car,
            contact_length,
            wheels,
            ..
        } => {
            let mut v = json!({
                "type": "half_car", "mass": car.mass, "inertia": car.inertia,
                "front": { "distance": car.front.distance, "suspension": suspension(&car.front.suspension) },
                "rear": { "distance": car.rear.distance, "suspension": suspension(&car.rear.suspension) },
                "contact_length": contact_length,
            });
            if let Some([f, r]) = wheels {
                v["front"]["wheel"] = wheel(f);
                v["rear"]["wheel"] = wheel(r);
            }
            v
        }
    };
    // The bilateral (glued) contact was the only one before `vehicle.contact`; the unilateral
    // default is the same motion wherever no wheel lifts off, so it stays out of the canonical
    // form and the bilateral one is named.
    if s.vehicle.contact() == ContactLaw::Bilateral {
        vehicle["contact"] = json!("bilateral");
    }
    vehicle
}

/// The road profile's canonical form (a file's by the digest of its resolved `ring` samples).
fn profile_value(s: &Scenario, ring: Option<&[f64]>) -> Value {
    match &s.road.profile {
        ProfileSpec::Harmonic {
            wavelength,
            amplitude,
            phase,
        } => {
            json!({ "type": "harmonic", "wavelength": wavelength, "amplitude": amplitude, "phase": phase })
        }
        ProfileSpec::File {
            wavelength,
            amplitude,
            path,
            unit,
            columns,
        } => {
            let samples = ring.map_or_else(
                || format!("unread:{}", path.display()),
                |r| {
                    let bytes: Vec<u8> = r.iter().flat_map(|v| v.to_bits().to_le_bytes()).collect();
                    sha256_hex(&bytes)
                },
            );
            let mut profile = json!({ "type": "file", "wavelength": wavelength, "amplitude": amplitude, "samples_sha256": samples });
            // Written only when given (picked columns) or when the columns' units differ, so the
            // digests of two-column files stay as they were; the samples' digest already holds
            // what they read.
            if let Some(c) = columns {
                let column = |c: &washboard_road::Column| match c {
                    washboard_road::Column::Index(i) => json!(i),
                    washboard_road::Column::Name(name) => json!(name),
                };
                profile["columns"] = json!({ "x": column(&c.x), "u": column(&c.u) });
            }
            if unit.x != unit.u {
                profile["unit"] = json!({ "x": unit.x.symbol(), "u": unit.u.symbol() });
            }
            profile
        }
        // An inline profile by the digest of its resolved ring samples, as a file's.
        ProfileSpec::Samples {
            wavelength,
            amplitude,
            ..
        } => {
            let samples = ring.map_or_else(
                || "unread:road.profile".to_string(),
                |r| {
                    let bytes: Vec<u8> = r.iter().flat_map(|v| v.to_bits().to_le_bytes()).collect();
                    sha256_hex(&bytes)
                },
            );
            json!({ "type": "samples", "wavelength": wavelength, "amplitude": amplitude, "samples_sha256": samples })
        }
        // The generated road is a function of these fields alone (platform-stable generator).
        ProfileSpec::Iso8608 {
            road, wavelength, ..
        } => {
            let amplitudes = match road.amplitudes {
                washboard_road::iso8608::Amplitudes::Fixed => "fixed",
                washboard_road::iso8608::Amplitudes::Rayleigh => "rayleigh",
            };
            json!({ "type": "iso8608", "wavelength": wavelength, "psd": road.gd_n0,
                    "waviness": road.waviness, "seed": road.seed,
                    "wavelengths": road.wavelengths.map(|(a, b)| [a, b]), "amplitudes": amplitudes })
        }
    }
}

/// The deformation law, its load basis, decay and road laws (each only where it differs from the earliest default).
fn deformation_value(s: &Scenario) -> Value {
    let mut deformation = match s.deformation {
        DeformationSpec::Linear { p } => json!({ "law": "linear", "p": p }),
        DeformationSpec::Power { p, exponent } => {
            json!({ "law": "power", "p": p, "exponent": exponent })
        }
    };
    // The load basis is written except for the linear law's default (so the digests of the
    // paper's runs stay as they were); the power law's default changed from the dynamic to the
    // total load, so it is always written there. The decay only where there is one.
    let power = matches!(s.deformation, DeformationSpec::Power { .. });
    if power || s.deposition.load != washboard_scenario::LoadBasis::Dynamic {
        deformation["load"] = json!(s.deposition.load.name());
    }
    if s.deposition.decay != 1.0 {
        deformation["decay"] = json!({ "exponent": s.deposition.decay });
    }
    // The road laws only where set (absent: the digests of earlier runs stay as they were);
    // every field of a set law is written, defaults filled in.
    let laws = &s.deposition.laws;
    if let Some(r) = &laws.relaxation {
        let mut v = json!({ "diffusivity": r.diffusivity, "per_second": r.per_second,
                            "interval": r.interval });
        if let Some(theta) = r.repose_angle {
            v["repose_angle"] = json!(theta);
        }
        deformation["relaxation"] = v;
    }
    if let Some(t) = &laws.transport {
        deformation["transport"] = json!({ "coefficient": t.coefficient,
            "rolling_resistance": t.rolling_resistance, "traction": t.traction });
    }
    if let Some(h) = &laws.hardening {
        deformation["hardening"] = json!({ "settlement_scale": h.settlement_scale,
            "exponent": h.exponent });
    }
    deformation
}

/// The solver settings (the passage kind and approach laps only where not the default).
fn solver_value(s: &Scenario) -> Value {
    let method = match s.solver.method {
        SolverMethod::Auto => "auto",
        SolverMethod::Exact => "exact",
        SolverMethod::Dopri5 => "dopri5",
        SolverMethod::Dop853 => "dop853",
    };
    let mut solver = json!({ "method": method, "rtol": s.solver.rtol, "atol": s.solver.atol,
                             "steady_tol": s.solver.steady_tol, "max_laps": s.solver.max_laps });
    // The passage kind and the approach laps arrived later: written only where they differ
    // from their defaults, so the digests of earlier runs stay valid.
    let passage = match s.solver.passage {
        PassageChoice::Auto => None,
        PassageChoice::Periodic => Some("periodic"),
        PassageChoice::Transient => Some("transient"),
    };
    if let Some(name) = passage {
        solver["passage"] = json!(name);
    }
    if s.solver.approach_laps != DEFAULT_APPROACH_LAPS {
        solver["approach_laps"] = json!(s.solver.approach_laps);
    }
    solver
}

/// The study and its inputs (fields added later only where set).
fn study_value(s: &Scenario) -> Value {
    match &s.study {
        StudySpec::Amplification => json!({ "type": "amplification" }),
        StudySpec::Map { quantity, x, y } => {
            let q = match quantity {
                MapQuantity::Amplification => "V",
                MapQuantity::GrowthSign => "growth_sign",
                MapQuantity::DeltaEps => "delta_eps",
            };
            let axis = |a: &washboard_scenario::Axis<MapGroup>| json!({ "group": map_group(a.group), "from": a.from, "to": a.to, "n": a.n });
            json!({ "type": "map", "quantity": q, "x": axis(x), "y": axis(y) })
        }
        StudySpec::SteadyState {
            harmonics,
            mhb_harmonics,
        } => {
            json!({ "type": "steady_state", "harmonics": harmonics, "mhb_harmonics": mhb_harmonics })
        }
        StudySpec::HbValidation {
            x,
            y,
            harmonics,
            mhb_harmonics,
        } => {
            let axis = |a: &washboard_scenario::Axis<QuarterGroup>| json!({ "group": quarter_group(a.group), "from": a.from, "to": a.to, "n": a.n });
            json!({ "type": "hb_validation", "x": axis(x), "y": axis(y),
                    "harmonics": harmonics, "mhb_harmonics": mhb_harmonics })
        }
        StudySpec::Multipass {
            vehicles,
            harmonics,
            stop,
            snapshot_every,
            passes_per_vehicle,
            track,
        } => {
            let mut study =
                json!({ "type": "multipass", "vehicles": vehicles, "harmonics": harmonics });
            // Left out while absent, so the digests of runs without them stay as they were.
            if !stop.is_empty() {
                study["stop"] = json!({ "amplitude_ratio": stop.amplitude_ratio, "iri": stop.iri,
                                        "lift_off_fraction": stop.lift_off_fraction });
            }
            if let Some(every) = snapshot_every {
                study["snapshot_every"] = json!(every);
            }
            if *passes_per_vehicle != 1 {
                study["passes_per_vehicle"] = json!(passes_per_vehicle);
            }
            // Left out for the harmonics (today's cascade), so those digests stay as they were.
            if *track != washboard_scenario::track::TrackSpec::Harmonics {
                study["track"] = track.to_json();
            }
            study
        }
        StudySpec::Stability(spec) => {
            let range = |r: &washboard_scenario::stability::Range| json!({ "from": r.from, "to": r.to, "n": r.n });
            let mut study = json!({ "type": "stability", "speed": range(&spec.speed) });
            if let Some(band) = &spec.wavelengths {
                study["wavelengths"] = range(band);
            }
            study
        }
    }
}

/// The canonical traffic: each class's vehicle written as the top-level one would be.
fn traffic(s: &Scenario, t: &washboard_scenario::traffic::TrafficSpec) -> Value {
    use washboard_scenario::traffic::SpeedSpec;
    let classes: Vec<Value> = t
        .classes
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let one = washboard_scenario::traffic::class_scenario(s, i, c.speed.reference());
            let speed = match c.speed {
                SpeedSpec::Fixed(v) => json!(v),
                SpeedSpec::Uniform { min, max } => {
                    json!({ "distribution": "uniform", "min": min, "max": max })
                }
                SpeedSpec::Normal {
                    mean,
                    std,
                    min,
                    max,
                } => {
                    json!({ "distribution": "normal", "mean": mean, "std": std, "min": min, "max": max })
                }
            };
            let mut class = json!({ "name": c.name, "share": c.share, "speed": speed,
                    "vehicle": canonical(&one, None)["vehicle"].clone() });
            // Left out while absent, so earlier digests stay as they were.
            if let Some(tau) = c.traction {
                class["traction"] = json!(tau);
            }
            class
        })
        .collect();
    json!({ "seed": t.seed, "order": t.order.name(), "classes": classes })
}

/// The canonical text of a JSON value: keys sorted at every level (whatever map type
/// serde_json was built with), no whitespace, numbers as serde_json writes them (shortest
/// round-trip form).
pub fn canonical_text(value: &Value) -> String {
    match value {
        Value::Object(map) => {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            let fields: Vec<String> = keys
                .into_iter()
                .map(|k| format!("{}:{}", Value::from(k.as_str()), canonical_text(&map[k])))
                .collect();
            format!("{{{}}}", fields.join(","))
        }
        Value::Array(items) => {
            let items: Vec<String> = items.iter().map(canonical_text).collect();
            format!("[{}]", items.join(","))
        }
        other => other.to_string(),
    }
}

/// The value with one spelling per number, for JSON as people type it (a sweep's values, a
/// base scenario's tree): integral floats below 2⁵³ in magnitude become integers (`1.0` → `1`;
/// `-0.0` stays a float), so that [`canonical_text`] of `1` and of `1.0` is the same. Typed
/// values (the canonical scenario) need no such step: their numbers have one type each.
pub fn one_spelling_per_number(value: &Value) -> Value {
    match value {
        Value::Number(n) if n.is_f64() => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if x.fract() == 0.0
                && x.abs() < 9_007_199_254_740_992.0
                && x.to_bits() != (-0.0f64).to_bits()
            {
                Value::from(x as i64)
            } else {
                value.clone()
            }
        }
        Value::Array(items) => Value::Array(items.iter().map(one_spelling_per_number).collect()),
        Value::Object(map) => Value::Object(
            map.iter()
                .map(|(k, v)| (k.clone(), one_spelling_per_number(v)))
                .collect(),
        ),
        other => other.clone(),
    }
}

/// The SHA-256 of the canonical JSON text.
pub fn digest(canonical: &Value) -> String {
    sha256_hex(canonical_text(canonical).as_bytes())
}

/// The identity a multipass checkpoint must match: the digest with `study.vehicles` left out
/// (it may be raised to extend a finished run).
pub fn resume_identity(canonical: &Value) -> String {
    let mut c = canonical.clone();
    if let Some(study) = c.get_mut("study").and_then(Value::as_object_mut) {
        study.remove("vehicles");
    }
    digest(&c)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One spelling per number: integral floats below 2⁵³ become integers, the rest keep their
    /// type, and every text parses back to the same number (2⁵³ itself stays a float, since
    /// above it not every integer is a float).
    #[test]
    fn one_spelling_per_number_keeps_every_value() {
        let two53 = 9_007_199_254_740_992.0f64;
        let cases = [
            (json!(1.0), "1"),
            (json!(-3.0), "-3"),
            (json!(-0.0), "-0.0"),
            (json!(0.5), "0.5"),
            (json!(two53 - 1.0), "9007199254740991"),
            (json!(two53), "9007199254740992.0"),
            (json!({"b": [2.0, 2.5], "a": 7}), r#"{"a":7,"b":[2,2.5]}"#),
        ];
        for (value, text) in cases {
            let got = canonical_text(&one_spelling_per_number(&value));
            assert_eq!(got, text, "{value}");
            let back: Value = serde_json::from_str(&got).unwrap();
            assert_eq!(
                back.as_f64().map(f64::to_bits),
                value.as_f64().map(f64::to_bits),
                "{got}"
            );
        }
    }
}
