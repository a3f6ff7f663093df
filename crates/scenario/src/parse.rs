//! Reading a scenario's JSON tree: the raw serde shapes of every part, the checks of each field
//! (every error names its dotted path) and [`from_value`], which assembles a validated
//! [`Scenario`].

pub(super) use super::vehicle::vehicle;
use super::*;
use serde::Deserialize;
use serde::de::DeserializeOwned;
use serde_json::Value;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    name: Option<String>,
    description: Option<String>,
    vehicle: Option<Value>,
    road: RawRoad,
    speed: Option<f64>,
    traffic: Option<Value>,
    deformation: Option<Value>,
    #[serde(default)]
    solver: SolverSpec,
    #[serde(default = "default_gravity")]
    gravity: f64,
    study: Value,
}

pub(super) fn default_gravity() -> f64 {
    9.81
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLinear {
    p: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPower {
    p: f64,
    exponent: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMap {
    quantity: MapQuantity,
    x: Axis<MapGroup>,
    y: Axis<MapGroup>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSteadyState {
    #[serde(default = "default_harmonics")]
    harmonics: usize,
    #[serde(default = "default_mhb_harmonics")]
    mhb_harmonics: usize,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawHbValidation {
    x: Axis<QuarterGroup>,
    y: Axis<QuarterGroup>,
    #[serde(default = "default_harmonics")]
    harmonics: usize,
    #[serde(default = "default_mhb_harmonics")]
    mhb_harmonics: usize,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMultipass {
    #[serde(default = "default_vehicles")]
    vehicles: usize,
    #[serde(default = "default_harmonics")]
    harmonics: usize,
    stop: Option<Value>,
    snapshot_every: Option<usize>,
    passes_per_vehicle: Option<Value>,
    track: Option<Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Empty {}

pub(super) fn default_harmonics() -> usize {
    10
}
pub(super) fn default_mhb_harmonics() -> usize {
    16
}
pub(super) fn default_vehicles() -> usize {
    100
}

/// Joins a parent path and a child key into a dotted path.
pub(super) fn join(parent: &str, child: &str) -> String {
    match (parent.is_empty(), child.is_empty() || child == ".") {
        (_, true) => parent.to_string(),
        (true, false) => child.to_string(),
        (false, false) => format!("{parent}.{child}"),
    }
}

/// Deserializes `value` into `T`, naming the full dotted path of any bad field.
/// A missing field is reported by serde at its parent: its own name is added to the path, so
/// that every error names the field (`vehicle: missing field` at the top names `vehicle`).
pub(super) fn parse_at<T: DeserializeOwned>(value: Value, path: &str) -> Result<T, ScenarioError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let message = e.inner().to_string();
        let mut at = join(path, &e.path().to_string());
        if let Some(name) = message
            .strip_prefix("missing field `")
            .and_then(|rest| rest.split_once('`'))
            .map(|(name, _)| name)
        {
            at = join(&at, name);
        }
        ScenarioError::new(at, message)
    })
}

/// Splits a tagged object `{ "<tag>": "kind", ... }` into its kind and the rest.
pub(super) fn split_tag(
    value: Value,
    path: &str,
    tag: &str,
) -> Result<(String, Value), ScenarioError> {
    let Value::Object(mut map) = value else {
        return Err(ScenarioError::new(
            path,
            format!("must be an object, got {value}"),
        ));
    };
    let kind = match map.remove(tag) {
        Some(Value::String(s)) => s,
        Some(other) => {
            return Err(ScenarioError::new(
                join(path, tag),
                format!("must be a string, got {other}"),
            ));
        }
        None => return Err(ScenarioError::new(join(path, tag), "missing field")),
    };
    Ok((kind, Value::Object(map)))
}

pub(super) fn unknown_kind(path: &str, tag: &str, kind: &str, expected: &[&str]) -> ScenarioError {
    ScenarioError::new(
        join(path, tag),
        format!(
            "unknown {tag} `{kind}`, expected one of: {}",
            expected.join(", ")
        ),
    )
}

/// Checks that a number is finite and positive.
pub(super) fn positive(path: &str, value: f64) -> Result<(), ScenarioError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(ScenarioError::new(
            path,
            format!("must be > 0, got {value}"),
        ));
    }
    Ok(())
}

/// Checks that a number is finite and ≥ 0.
pub(super) fn non_negative(path: &str, value: f64) -> Result<(), ScenarioError> {
    if !value.is_finite() || value < 0.0 {
        return Err(ScenarioError::new(
            path,
            format!("must be >= 0, got {value}"),
        ));
    }
    Ok(())
}

/// Checks that a number is finite.
pub(super) fn finite(path: &str, value: f64) -> Result<(), ScenarioError> {
    if !value.is_finite() {
        return Err(ScenarioError::new(
            path,
            format!("must be a finite number, got {value}"),
        ));
    }
    Ok(())
}

/// The `deformation` object: the law, and how the loads enter it (`load`, `decay`, see
/// [`super::deposition`]).
pub(super) fn deformation(
    value: Option<Value>,
) -> Result<(DeformationSpec, DepositionSpec), ScenarioError> {
    let Some(value) = value else {
        return Ok((
            DeformationSpec::Linear { p: 0.0 },
            DepositionSpec::default_for(false),
        ));
    };
    let path = "deformation";
    let (kind, mut rest) = split_tag(value, path, "law")?;
    match kind.as_str() {
        "linear" => {
            let deposition = super::deposition::take(&mut rest, false)?;
            let raw: RawLinear = parse_at(rest, path)?;
            finite("deformation.p", raw.p)?;
            Ok((DeformationSpec::Linear { p: raw.p }, deposition))
        }
        "power" => {
            let deposition = super::deposition::take(&mut rest, true)?;
            let raw: RawPower = parse_at(rest, path)?;
            finite("deformation.p", raw.p)?;
            positive("deformation.exponent", raw.exponent)?;
            let law = DeformationSpec::Power {
                p: raw.p,
                exponent: raw.exponent,
            };
            Ok((law, deposition))
        }
        other => Err(unknown_kind(path, "law", other, &["linear", "power"])),
    }
}

pub(super) fn axis<G>(axis: &Axis<G>, path: &str) -> Result<(), ScenarioError> {
    finite(&join(path, "from"), axis.from)?;
    finite(&join(path, "to"), axis.to)?;
    if axis.n < 2 {
        return Err(ScenarioError::new(
            join(path, "n"),
            format!("must be >= 2, got {}", axis.n),
        ));
    }
    if axis.n > 4001 {
        return Err(ScenarioError::new(
            join(path, "n"),
            format!("must be <= 4001, got {}", axis.n),
        ));
    }
    Ok(())
}

/// Checks both axes of a two-group study: each valid, and over different groups.
pub(super) fn axes<G: PartialEq>(x: &Axis<G>, y: &Axis<G>) -> Result<(), ScenarioError> {
    axis(x, "study.x")?;
    axis(y, "study.y")?;
    if x.group == y.group {
        return Err(ScenarioError::new(
            "study.y.group",
            "must differ from study.x.group",
        ));
    }
    Ok(())
}

/// Checks the harmonic counts of the steady-state studies.
pub(super) fn harmonic_counts(harmonics: usize, mhb_harmonics: usize) -> Result<(), ScenarioError> {
    count("study.harmonics", harmonics, 1, 256)?;
    count("study.mhb_harmonics", mhb_harmonics, 1, 256)
}

pub(super) fn count(path: &str, value: usize, min: usize, max: usize) -> Result<(), ScenarioError> {
    if value < min || value > max {
        return Err(ScenarioError::new(
            path,
            format!("must lie in [{min}, {max}], got {value}"),
        ));
    }
    Ok(())
}

/// The `study` object; `road` resolves and checks `study.track` of a multipass study.
pub(super) fn study(value: Value, road: &RoadSpec) -> Result<StudySpec, ScenarioError> {
    let path = "study";
    let (kind, rest) = split_tag(value, path, "type")?;
    match kind.as_str() {
        "amplification" => {
            let _: Empty = parse_at(rest, path)?;
            Ok(StudySpec::Amplification)
        }
        "map" => {
            let raw: RawMap = parse_at(rest, path)?;
            axes(&raw.x, &raw.y)?;
            Ok(StudySpec::Map {
                quantity: raw.quantity,
                x: raw.x,
                y: raw.y,
            })
        }
        "steady_state" => {
            let raw: RawSteadyState = parse_at(rest, path)?;
            harmonic_counts(raw.harmonics, raw.mhb_harmonics)?;
            Ok(StudySpec::SteadyState {
                harmonics: raw.harmonics,
                mhb_harmonics: raw.mhb_harmonics,
            })
        }
        "hb_validation" => {
            let raw: RawHbValidation = parse_at(rest, path)?;
            axes(&raw.x, &raw.y)?;
            harmonic_counts(raw.harmonics, raw.mhb_harmonics)?;
            Ok(StudySpec::HbValidation {
                x: raw.x,
                y: raw.y,
                harmonics: raw.harmonics,
                mhb_harmonics: raw.mhb_harmonics,
            })
        }
        "multipass" => {
            let raw: RawMultipass = parse_at(rest, path)?;
            count("study.vehicles", raw.vehicles, 1, 100_000)?;
            count("study.harmonics", raw.harmonics, 1, 256)?;
            stop::check_snapshot_every(raw.snapshot_every)?;
            Ok(StudySpec::Multipass {
                vehicles: raw.vehicles,
                harmonics: raw.harmonics,
                stop: stop::parse_stop(raw.stop)?,
                snapshot_every: raw.snapshot_every,
                passes_per_vehicle: super::deposition::passes_per_vehicle(raw.passes_per_vehicle)?,
                track: super::track::parse(raw.track, road)?,
            })
        }
        "stability" => Ok(StudySpec::Stability(super::stability::parse(rest)?)),
        other => Err(unknown_kind(
            path,
            "type",
            other,
            &[
                "amplification",
                "map",
                "steady_state",
                "hb_validation",
                "multipass",
                "stability",
            ],
        )),
    }
}

/// Checks combinations of fields that are each valid alone.
pub(super) fn combinations(s: &Scenario) -> Result<(), ScenarioError> {
    if s.traffic.is_some() {
        if !matches!(
            s.study,
            StudySpec::Multipass { .. } | StudySpec::Stability(_)
        ) {
            return Err(ScenarioError::new(
                "traffic",
                format!(
                    "`{}` takes one vehicle at one speed (top-level `vehicle` and `speed`); `traffic` is for `multipass` and `stability`",
                    s.study.kind()
                ),
            ));
        }
        return super::traffic::check_each_class(
            s,
            one_vehicle_combinations,
            super::traffic::under_class,
        );
    }
    one_vehicle_combinations(s)
}

fn one_vehicle_combinations(s: &Scenario) -> Result<(), ScenarioError> {
    match (&s.study, &s.vehicle) {
        (StudySpec::Amplification | StudySpec::Map { .. }, v) if !v.is_linear() => {
            Err(ScenarioError::new(
                "study.type",
                format!(
                    "`{}` needs a linear vehicle (bilinear = friction = cubic_stiffness = 0); use `steady_state` or `multipass` for nonlinear suspensions",
                    s.study.kind()
                ),
            ))
        }
        (
            StudySpec::SteadyState { .. } | StudySpec::HbValidation { .. },
            VehicleSpec::HalfCar { .. },
        ) => Err(ScenarioError::new(
            "vehicle.type",
            format!(
                "`{}` is a quarter-car study; got a half_car",
                s.study.kind()
            ),
        )),
        (StudySpec::SteadyState { .. } | StudySpec::HbValidation { .. }, _)
            if !matches!(s.road.profile, ProfileSpec::Harmonic { .. }) =>
        {
            Err(ScenarioError::new(
                "road.profile.type",
                format!("`{}` needs a harmonic road", s.study.kind()),
            ))
        }
        (StudySpec::Map { x, y, .. }, VehicleSpec::QuarterCar { .. }) => {
            for (axis, path) in [(x, "study.x.group"), (y, "study.y.group")] {
                if !matches!(axis.group, MapGroup::Eta | MapGroup::BetaHat) {
                    return Err(ScenarioError::new(
                        path,
                        "a quarter car has only the groups `eta` and `beta_hat` (β̂ = 2β); use a half_car for mu, xi, gamma",
                    ));
                }
            }
            Ok(())
        }
        (StudySpec::Multipass { harmonics, .. }, vehicle) => {
            let resolved = s.road.samples_per_wavelength / 2;
            if *harmonics > resolved {
                return Err(ScenarioError::new(
                    "study.harmonics",
                    format!(
                        "at most samples_per_wavelength/2 = {resolved} harmonics are resolved, got {harmonics}"
                    ),
                ));
            }
            let piecewise_linear_quarter_car = matches!(vehicle,
                VehicleSpec::QuarterCar { car, .. } if car.suspension.cubic_stiffness == 0.0);
            if s.solver.method == SolverMethod::Exact && !piecewise_linear_quarter_car {
                return Err(ScenarioError::new(
                    "solver.method",
                    "`exact` needs a piecewise-linear quarter car (cubic_stiffness = 0); use `auto`, `dopri5` or `dop853`",
                ));
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// The top-level `vehicle` and `speed`, or `traffic` in their place (never both): the vehicle's
/// JSON (still to parse), the speed (with traffic: the first class's reference speed) and the
/// traffic.
#[allow(clippy::type_complexity)]
fn vehicle_and_speed(
    vehicle: Option<Value>,
    speed: Option<f64>,
    traffic: Option<Value>,
) -> Result<(Option<Value>, f64, Option<super::traffic::TrafficSpec>), ScenarioError> {
    let Some(traffic) = traffic else {
        let speed = speed.ok_or_else(|| ScenarioError::new("speed", "missing field `speed`"))?;
        positive("speed", speed)?;
        if vehicle.is_none() {
            return Err(ScenarioError::new("vehicle", "missing field `vehicle`"));
        }
        return Ok((vehicle, speed, None));
    };
    for (given, field) in [(vehicle.is_some(), "vehicle"), (speed.is_some(), "speed")] {
        if given {
            return Err(ScenarioError::new(
                field,
                format!(
                    "not allowed beside `traffic`: each traffic class has its own {field} (remove one of them)"
                ),
            ));
        }
    }
    let traffic = super::traffic::parse_traffic(traffic)?;
    let speed = traffic.classes[0].speed.reference();
    Ok((None, speed, Some(traffic)))
}

/// Parses and validates a scenario from its JSON tree. `default_name` (the file stem) is used
/// when the scenario has no `name`.
pub fn from_value(value: Value, default_name: &str) -> Result<Scenario, ScenarioError> {
    if !value.is_object() {
        return Err(ScenarioError::new("", "a scenario must be a JSON object"));
    }
    // serde's structs would read an array positionally (`solver = [1, 2]` as rtol, atol): only
    // the list fields may hold one.
    if let Some((path, array)) = crate::json::first_array(&value, "") {
        return Err(ScenarioError::new(
            path,
            format!(
                "got the array {array}; only {} hold lists",
                crate::json::LIST_FIELDS.join(", ")
            ),
        ));
    }
    let raw: RawScenario = parse_at(value, "")?;
    let (vehicle_value, speed, traffic) = vehicle_and_speed(raw.vehicle, raw.speed, raw.traffic)?;
    positive("gravity", raw.gravity)?;
    positive("solver.rtol", raw.solver.rtol)?;
    positive("solver.atol", raw.solver.atol)?;
    positive("solver.steady_tol", raw.solver.steady_tol)?;
    count("solver.max_laps", raw.solver.max_laps, 1, 1_000_000)?;
    count(
        "solver.approach_laps",
        raw.solver.approach_laps,
        0,
        1_000_000,
    )?;
    let geometry = road::ring_geometry(&raw.road)?;
    let name = match raw.name {
        Some(n) if n.trim().is_empty() => {
            return Err(ScenarioError::new("name", "must not be empty"));
        }
        Some(n) if n.contains(['/', '\\']) || n == "." || n == ".." => {
            return Err(ScenarioError::new(
                "name",
                format!("must be a plain folder name, got `{n}`"),
            ));
        }
        Some(n) => n,
        None => default_name.to_string(),
    };
    // In the order of the fields, so that the first bad one is reported.
    let vehicle = match (vehicle_value, &traffic) {
        (Some(v), _) => vehicle(v)?,
        (None, Some(t)) => t.classes[0].vehicle,
        (None, None) => return Err(ScenarioError::new("vehicle", "missing field `vehicle`")),
    };
    let road = road::road_spec(raw.road.profile, geometry)?;
    let (deformation, deposition) = deformation(raw.deformation)?;
    let study = study(raw.study, &road)?;
    let scenario = Scenario {
        name,
        description: raw.description,
        vehicle,
        road,
        speed,
        traffic,
        deformation,
        deposition,
        solver: raw.solver,
        gravity: raw.gravity,
        study,
    };
    combinations(&scenario)?;
    crate::limits::check(&scenario)?;
    Ok(scenario)
}
