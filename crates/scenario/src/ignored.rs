//! The fields each study ignores or overrides, in one table ([`table`]), and what happens when a
//! scenario sets one:
//!
//! - **`--set` of such a field is an error** (exit 2, naming the field and why): an override on
//!   the command line is a request to change the result, and this one would change nothing.
//! - **In the scenario file**, a field the format makes optional (it has a default) that holds
//!   a value other than its default gives a **warning** on stderr and in `summary.json`'s
//!   `warnings`. Fields the format requires (`speed`, `damping`, `road.ring_wavelengths`, …) must
//!   be written even where a study does not use them, so they give none.
//!
//! | study | field | why |
//! |---|---|---|
//! | every study but `multipass` | `road.profile.type` (not harmonic) and a file profile's `road.profile.columns`, `road.profile.unit` | the study uses a harmonic road of the profile's wavelength, the file is not read |
//! | `amplification`, `map` | `solver`, `gravity`, `road.ring_wavelengths`, `road.samples_per_wavelength`, `road.profile.phase`, `deformation.load`, `deformation.decay`, `deformation.relaxation`, `deformation.transport`, `deformation.hardening` | one passage in the frequency domain: no integration, no static load, no ring; V and Δε do not depend on the road's phase, come from the dynamic force (the total load adds a uniform settlement only), the first pass has decay factor 1, and the road laws act on the ring |
//! | `map` | the parameter its axis group sets: `eta` → `speed`, `mu` → `vehicle.inertia`, `xi` → `vehicle.rear.suspension.stiffness`, `gamma` → `vehicle.rear.distance`, `beta_hat` → every `damping` | set at every grid point |
//! | `steady_state`, `hb_validation` | `deformation`, `gravity`, `vehicle.contact_length`, `road.ring_wavelengths`, `road.samples_per_wavelength` | one steady state on the analytic (rigid, unsampled) harmonic road, with point contact |
//! | `hb_validation` | `eta` → `speed`, `beta` → `vehicle.suspension.damping`, `zeta` → `vehicle.suspension.bilinear`, `r` → `vehicle.suspension.friction` | set at every grid point |
//! | `stability` | `speed` (and each traffic class's `speed`), `solver`, `gravity`, `road.profile` (its shape: type, amplitude, phase, a file's columns and unit), `deformation.load`, `deformation.decay`, `deformation.hardening` | the linear growth of each mode of a flat road at every speed of `study.speed`: nothing is integrated, the static load and the road's initial shape hold no mode, and a fresh road has decay and hardening factor 1 |
//! | `multipass` | — | every field is used |

use crate::{
    DeformationSpec, DepositionSpec, LoadBasis, MapGroup, ProfileSpec, QuarterGroup, Scenario,
    SolverSpec, StudySpec, VehicleSpec,
};
use washboard_error::ScenarioError;

/// A field that the scenario's study ignores or overrides.
#[derive(Debug, Clone, PartialEq)]
pub struct Unused {
    /// Dotted field path (an object path covers every field inside it).
    pub path: String,
    /// Why the study does not use the value.
    pub why: String,
    /// Whether the scenario holds a value other than the format's default there (always false
    /// for a field the format requires: it has no default).
    pub set_to_non_default: bool,
}

fn entry(path: &str, why: &str, set_to_non_default: bool) -> Unused {
    Unused {
        path: path.to_string(),
        why: why.to_string(),
        set_to_non_default,
    }
}

/// The fields of `s` that its study ignores or overrides (the module's table).
pub fn table(s: &Scenario) -> Vec<Unused> {
    let kind = s.study.kind();
    let mut out = Vec::new();
    let phase = match s.road.profile {
        ProfileSpec::Harmonic { phase, .. } => phase,
        ProfileSpec::File { .. } | ProfileSpec::Samples { .. } | ProfileSpec::Iso8608 { .. } => 0.0,
    };
    if !matches!(
        s.study,
        StudySpec::Multipass { .. } | StudySpec::Stability(_)
    ) {
        let why = "only `multipass` drives over the sampled ring: this study uses a harmonic road of the profile's wavelength";
        out.push(entry(
            "road.profile.type",
            why,
            !matches!(s.road.profile, ProfileSpec::Harmonic { .. }),
        ));
        if let ProfileSpec::File { unit, columns, .. } = &s.road.profile {
            out.push(entry("road.profile.columns", why, columns.is_some()));
            out.push(entry(
                "road.profile.unit",
                why,
                *unit != washboard_road::ColumnUnits::default(),
            ));
        }
    }
    let no_ring = "the study uses the analytic harmonic road, not the sampled ring";
    match &s.study {
        StudySpec::Amplification | StudySpec::Map { .. } => {
            let why = format!("`{kind}` computes one passage in the frequency domain");
            out.push(entry(
                "solver",
                &format!("{why}: nothing is integrated"),
                s.solver != SolverSpec::default(),
            ));
            out.push(entry(
                "gravity",
                &format!("{why}: the static load does not enter V or Δε"),
                s.gravity != 9.81,
            ));
            out.push(entry("road.ring_wavelengths", no_ring, false));
            out.push(entry("road.samples_per_wavelength", no_ring, false));
            out.push(entry(
                "road.profile.phase",
                "V and Δε do not depend on the road's phase",
                phase != 0.0,
            ));
            out.push(entry(
                "deformation.load",
                &format!("{why}: V and Δε come from the dynamic force; the total load only adds a uniform settlement, which no harmonic holds"),
                s.deposition.load != LoadBasis::Dynamic,
            ));
            out.push(entry(
                "deformation.decay",
                &format!("{why}: the first pass has the decay factor 1"),
                s.deposition.decay != 1.0,
            ));
            let laws = &s.deposition.laws;
            for (path, set) in [
                ("deformation.relaxation", laws.relaxation.is_some()),
                ("deformation.transport", laws.transport.is_some()),
                ("deformation.hardening", laws.hardening.is_some()),
            ] {
                out.push(entry(
                    path,
                    &format!("{why}: V and Δε are the vertical law's (the road laws act on the sampled ring of `multipass`)"),
                    set,
                ));
            }
        }
        StudySpec::SteadyState { .. } | StudySpec::HbValidation { .. } => {
            let why = format!(
                "`{kind}` computes one steady state on the analytic harmonic road (rigid, point contact)"
            );
            out.push(entry(
                "deformation",
                &format!("{why}: nothing deforms"),
                s.deformation.p() != 0.0
                    || s.deposition
                        != DepositionSpec::default_for(matches!(
                            s.deformation,
                            DeformationSpec::Power { .. }
                        )),
            ));
            out.push(entry(
                "gravity",
                &format!("{why}: no static load enters"),
                s.gravity != 9.81,
            ));
            out.push(entry(
                "solver.passage",
                &format!("{why}: its steady state is periodic by construction"),
                s.solver.passage != crate::PassageChoice::Auto,
            ));
            out.push(entry(
                "solver.approach_laps",
                &format!("{why}: there are no transient passages"),
                s.solver.approach_laps != crate::DEFAULT_APPROACH_LAPS,
            ));
            out.push(entry(
                "vehicle.contact_length",
                &format!("{why}: the tyre patch is not modelled here"),
                s.vehicle.contact_length() != 0.0,
            ));
            out.push(entry("road.ring_wavelengths", no_ring, false));
            out.push(entry("road.samples_per_wavelength", no_ring, false));
        }
        StudySpec::Stability(_) => stability_entries(s, &mut out),
        StudySpec::Multipass { .. } => {}
    }
    match &s.study {
        StudySpec::Map { x, y, .. } => {
            for (axis, name) in [(x, "study.x"), (y, "study.y")] {
                for (path, non_default) in map_group_fields(axis.group, &s.vehicle) {
                    let why = axis_why(kind, name, crate::groups::key(axis.group));
                    out.push(entry(path, &why, non_default));
                }
            }
        }
        StudySpec::HbValidation { x, y, .. } => {
            for (axis, name) in [(x, "study.x"), (y, "study.y")] {
                let VehicleSpec::QuarterCar { car, .. } = &s.vehicle else {
                    continue;
                };
                let susp = &car.suspension;
                let (path, non_default) = match axis.group {
                    QuarterGroup::Eta => ("speed", false),
                    QuarterGroup::Beta => ("vehicle.suspension.damping", false),
                    QuarterGroup::Zeta => ("vehicle.suspension.bilinear", susp.bilinear != 0.0),
                    QuarterGroup::R => ("vehicle.suspension.friction", susp.friction != 0.0),
                };
                let why = axis_why(kind, name, crate::groups::quarter_key(axis.group));
                out.push(entry(path, &why, non_default));
            }
        }
        _ => {}
    }
    out
}

fn axis_why(kind: &str, axis: &str, group: &str) -> String {
    format!(
        "the `{kind}` axis {axis} (group `{group}`) sets it at every grid point; change {axis}.from/to instead"
    )
}

/// The fields a map group sets, per vehicle type (all required by the format: no defaults).
fn map_group_fields(group: MapGroup, vehicle: &VehicleSpec) -> Vec<(&'static str, bool)> {
    let half = matches!(vehicle, VehicleSpec::HalfCar { .. });
    match group {
        MapGroup::Eta => vec![("speed", false)],
        MapGroup::Mu => vec![("vehicle.inertia", false)],
        MapGroup::Xi => vec![("vehicle.rear.suspension.stiffness", false)],
        MapGroup::Gamma => vec![("vehicle.rear.distance", false)],
        MapGroup::BetaHat if half => vec![
            ("vehicle.front.suspension.damping", false),
            ("vehicle.rear.suspension.damping", false),
        ],
        MapGroup::BetaHat => vec![("vehicle.suspension.damping", false)],
    }
}

/// True when `set_path` (a `--set` path) sets the field `field` or a field inside it: a key
/// below it or an element of it (`road.profile.wavelengths[0]` is inside
/// `road.profile.wavelengths`, see [`crate::path::within`]).
fn covers(field: &str, set_path: &str) -> bool {
    crate::path::within(set_path, field)
}

/// Rejects a `--set PATH=VALUE` whose field the study ignores or overrides.
///
/// Errors: a [`ScenarioError`] at the `--set` path saying which study ignores it and why.
pub fn check_overrides(s: &Scenario, overrides: &[String]) -> Result<(), ScenarioError> {
    let unused = table(s);
    for assignment in overrides {
        let Some((path, _)) = assignment.split_once('=') else {
            continue;
        };
        let path = path.trim();
        if let Some(u) = unused.iter().find(|u| covers(&u.path, path)) {
            return Err(ScenarioError::new(
                path,
                format!(
                    "--set has no effect on a `{}` study: {}",
                    s.study.kind(),
                    u.why
                ),
            ));
        }
    }
    Ok(())
}

/// Warnings for the optional fields the scenario sets to a non-default value that its study
/// ignores or overrides (module docs).
pub fn warnings(s: &Scenario) -> Vec<String> {
    table(s)
        .into_iter()
        .filter(|u| u.set_to_non_default)
        .map(|u| {
            format!(
                "{}: ignored by the `{}` study ({})",
                u.path,
                s.study.kind(),
                u.why
            )
        })
        .collect()
}

/// The `stability` rows of the module's table.
fn stability_entries(s: &Scenario, out: &mut Vec<Unused>) {
    let why = "`stability` computes the linear growth of each mode of a flat road";
    out.push(entry(
        "speed",
        &format!("{why} at every speed of `study.speed`"),
        false,
    ));
    if let Some(t) = &s.traffic {
        for i in 0..t.classes.len() {
            out.push(entry(
                &format!("traffic.classes[{i}].speed"),
                &format!("{why}: every class drives at each speed of `study.speed`"),
                false,
            ));
        }
    }
    out.push(entry(
        "solver",
        &format!("{why}: nothing is integrated"),
        s.solver != SolverSpec::default(),
    ));
    out.push(entry(
        "gravity",
        &format!("{why}: the static load is uniform and holds no mode"),
        s.gravity != 9.81,
    ));
    let shape = format!(
        "{why}: a mode's growth does not depend on the road's initial shape (only the ring's length and spacing are used)"
    );
    match &s.road.profile {
        ProfileSpec::Harmonic { phase, .. } => {
            out.push(entry("road.profile.amplitude", &shape, false));
            out.push(entry("road.profile.phase", &shape, *phase != 0.0));
        }
        ProfileSpec::File { unit, columns, .. } => {
            out.push(entry("road.profile.columns", &shape, columns.is_some()));
            out.push(entry(
                "road.profile.unit",
                &shape,
                *unit != washboard_road::ColumnUnits::default(),
            ));
        }
        ProfileSpec::Samples { .. } | ProfileSpec::Iso8608 { .. } => {
            out.push(entry("road.profile", &shape, false))
        }
    }
    if s.vehicle.rigid_wheel().is_none() {
        // (a rigid wheel's shifted deposit of the static load is a mode's: the load is used)
        out.push(entry(
            "deformation.load",
            &format!("{why}: the total load adds a uniform settlement only"),
            s.deposition.load != LoadBasis::Dynamic,
        ));
    }
    out.push(entry(
        "deformation.decay",
        &format!("{why}: a fresh road has the decay factor 1"),
        s.deposition.decay != 1.0,
    ));
    out.push(entry(
        "deformation.hardening",
        &format!("{why}: a fresh road has not settled yet, so its hardening factor is 1"),
        s.deposition.laws.hardening.is_some(),
    ));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::from_value;
    use serde_json::json;

    fn quarter(study: serde_json::Value) -> serde_json::Value {
        json!({
            "vehicle": { "type": "quarter_car", "mass": 1.0,
                "suspension": { "stiffness": 1.0, "damping": 0.2 } },
            "road": { "profile": { "type": "harmonic", "wavelength": std::f64::consts::TAU, "amplitude": 1.0 },
                      "ring_wavelengths": 1, "samples_per_wavelength": 64 },
            "speed": 1.5,
            "study": study
        })
    }

    fn axis(group: &str) -> serde_json::Value {
        json!({ "group": group, "from": 0.1, "to": 1.0, "n": 3 })
    }

    #[test]
    fn an_override_the_axis_replaces_is_an_error_naming_the_field() {
        let s = from_value(
            quarter(
                json!({"type": "map", "quantity": "V", "x": axis("eta"), "y": axis("beta_hat")}),
            ),
            "x",
        )
        .unwrap();
        let e = check_overrides(&s, &["speed=20".into()]).unwrap_err();
        assert_eq!(e.path, "speed");
        assert!(
            e.message.contains("study.x") && e.message.contains("eta"),
            "{e}"
        );
        let e = check_overrides(&s, &["vehicle.suspension.damping=3".into()]).unwrap_err();
        assert!(e.message.contains("study.y"), "{e}");
        let e = check_overrides(&s, &["solver.rtol=1e-6".into()]).unwrap_err();
        assert_eq!(e.path, "solver.rtol");
        // Used fields pass; `vehicle.suspension.stiffness` is not covered by `damping`.
        check_overrides(
            &s,
            &[
                "vehicle.suspension.stiffness=2".into(),
                "deformation.p=1".into(),
            ],
        )
        .unwrap();
    }

    #[test]
    fn a_field_covers_its_keys_and_its_list_elements() {
        assert!(covers(
            "road.profile.wavelengths",
            "road.profile.wavelengths[0]"
        ));
        assert!(covers("road.profile.columns", "road.profile.columns.u"));
        assert!(covers("traffic.classes", "traffic.classes[1].share"));
        assert!(!covers("traffic.classes[1]", "traffic.classes[10].share"));
        assert!(!covers(
            "road.profile.wavelength",
            "road.profile.wavelengths[0]"
        ));
    }

    #[test]
    fn optional_fields_a_study_ignores_warn_required_ones_do_not() {
        let mut v = quarter(json!({"type": "steady_state"}));
        v["vehicle"]["contact_length"] = json!(0.5);
        v["deformation"] = json!({"law": "linear", "p": 0.01});
        let w = warnings(&from_value(v, "x").unwrap());
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(w[0].starts_with("deformation:") && w[1].starts_with("vehicle.contact_length:"));
        // The same values at their defaults, and the required ring fields: silent.
        let w = warnings(&from_value(quarter(json!({"type": "steady_state"})), "x").unwrap());
        assert!(w.is_empty(), "{w:?}");
        // multipass uses everything.
        let mut v = quarter(json!({"type": "multipass", "vehicles": 1, "harmonics": 2}));
        v["gravity"] = json!(1.0);
        assert!(table(&from_value(v, "x").unwrap()).is_empty());
    }
}
