//! The plan stage: everything a run needs, resolved and checked once from a validated
//! [`Scenario`] before any work (design, then build). `washboard check` builds the plan too, so
//! whatever `run` would reject is rejected by `check` with the same message (exit 2, field named).
//!
//! [`Plan::new`] resolves: the dimensionless groups (typed), the run identity (a canonical
//! digest, [`identity`]), the cost estimate against its documented limits ([`cost`]), and per
//! study what it runs on — for `multipass` the initial ring (every check of a CSV profile), the
//! contact patch, the deformation law, the passage configuration and which driver runs, the
//! linear vehicle for the predictions, the tracked harmonic bins and the short-wave report.

pub mod cost;
pub mod detmath;
mod digest;
pub mod identity;
pub mod linear;
mod multipass;
pub mod pass_theory;
#[cfg(test)]
mod pass_theory_tests;
mod rigid_wheel;
pub mod ring;
pub mod road_laws;
pub mod scales;
pub mod scaling;
mod short_wave;
pub mod solver;
pub mod stability;
mod study_plans;
mod theory_error;
pub mod track;
pub mod traffic;

pub use cost::{Cost, CostItem};
pub use multipass::{MultipassPlan, ShortWave};
pub use theory_error::TheoryError;

use linear::linear_p;
use washboard_error::{Error, ScenarioError};
use washboard_harmonic::linear::LinearVehicle;
use washboard_road::HarmonicRoad;
use washboard_scenario::groups::Groups;
use washboard_scenario::{ProfileSpec, Scenario, StudySpec, VehicleSpec};

/// How a plan is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PlanOptions {
    /// Build the plan even where the cost estimate exceeds its limit (`--force`).
    pub force: bool,
}

/// What each study runs on.
#[derive(Debug, Clone)]
pub enum StudyPlan {
    /// `amplification`: the linear vehicle and its passage.
    Amplification {
        /// The (validated linear) vehicle.
        linear: LinearVehicle,
        /// The passage: operating point, p [m/N], patch factor, reference stiffness.
        passage: linear::LinearPassagePlan,
    },
    /// `map`: the base point's passage (axes checked).
    Map {
        /// The base passage: operating point, p [m/N], patch factor, reference stiffness.
        passage: linear::LinearPassagePlan,
    },
    /// `steady_state`: the quarter car on the harmonic road.
    SteadyState {
        /// The car.
        car: washboard_vehicle::QuarterCar,
        /// The road.
        road: HarmonicRoad,
    },
    /// `hb_validation`: the base quarter car on the harmonic road (axes checked).
    HbValidation {
        /// The car.
        car: washboard_vehicle::QuarterCar,
        /// The road.
        road: HarmonicRoad,
    },
    /// `multipass`: see [`MultipassPlan`].
    Multipass(Box<MultipassPlan>),
    /// `stability`: see [`stability::StabilityPlan`].
    Stability(Box<stability::StabilityPlan>),
}

/// A resolved, checked scenario.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The validated scenario.
    pub scenario: Scenario,
    /// The dimensionless groups.
    pub groups: Groups,
    /// The run identity: SHA-256 of the canonical scenario (see [`identity`]).
    pub identity: String,
    /// The cost estimate.
    pub cost: Cost,
    /// What the study runs on.
    pub study: StudyPlan,
}

fn invalid(path: &str, message: impl Into<String>) -> Error {
    Error::Invalid(ScenarioError::new(path, message))
}

fn linear_vehicle(v: &VehicleSpec) -> Result<LinearVehicle, Error> {
    crate::linear::linear_vehicle(v).map_err(|e| invalid("vehicle", format!("{e}")))
}

fn harmonic_quarter_car(
    s: &Scenario,
) -> Result<(washboard_vehicle::QuarterCar, HarmonicRoad), Error> {
    let VehicleSpec::QuarterCar { car, wheel, .. } = s.vehicle else {
        return Err(invalid("vehicle.type", "the study needs a quarter car"));
    };
    if wheel.is_some() {
        return Err(invalid(
            "vehicle.wheel",
            format!(
                "`{}` solves the paper's lumped quarter car; drop the wheel, or use `multipass` for the two-mass car",
                s.study.kind()
            ),
        ));
    }
    let ProfileSpec::Harmonic {
        wavelength,
        amplitude,
        phase,
    } = s.road.profile
    else {
        return Err(invalid(
            "road.profile.type",
            "the study needs a harmonic road",
        ));
    };
    Ok((
        car,
        HarmonicRoad {
            amplitude,
            wavelength,
            phase,
        },
    ))
}

/// Derived quantities every study divides by: finite, or the field that makes them overflow is
/// named (extreme but valid values would otherwise turn into NaN mid-run).
fn check_derived(s: &Scenario) -> Result<(), Error> {
    let finite = |path: &str, what: &str, v: f64| {
        if v.is_finite() {
            Ok(())
        } else {
            Err(invalid(
                path,
                format!("{what} = {v} is not finite: the value is too extreme"),
            ))
        }
    };
    let g = s.vehicle.mass() * s.gravity;
    finite("gravity", "the static load m·g", g)?;
    finite(
        "road.profile.wavelength",
        "the wavenumber 2π/λ",
        s.road.wavenumber(),
    )?;
    finite(
        "road.samples_per_wavelength",
        "the spacing Δx",
        s.road.spacing(),
    )?;
    let lap = s.road.samples() as f64 * s.road.spacing() / s.speed;
    finite("speed", "the lap time N·Δx/v", lap)?;
    let omega = s.speed * s.road.wavenumber();
    finite("speed", "the road frequency v·Ω_w", omega)?;
    match &s.vehicle {
        VehicleSpec::QuarterCar { car, .. } => {
            let w0 = (car.suspension.stiffness / car.mass).sqrt();
            finite("vehicle.mass", "the natural frequency √(c/m)", w0)?;
            if w0 <= 0.0 {
                return Err(invalid(
                    "vehicle.mass",
                    "the natural frequency √(c/m) underflows to 0",
                ));
            }
            finite(
                "vehicle.suspension.damping",
                "d/m",
                car.suspension.damping / car.mass,
            )?;
            finite("speed", "the lap in natural periods", lap * w0)?;
        }
        VehicleSpec::HalfCar { car, .. } => {
            for (path, s_) in [
                ("front", &car.front.suspension),
                ("rear", &car.rear.suspension),
            ] {
                let w0 = (s_.stiffness / car.mass).sqrt();
                finite(
                    &format!("vehicle.{path}.suspension.stiffness"),
                    "√(c/m)",
                    w0,
                )?;
                if w0 <= 0.0 {
                    return Err(invalid(
                        "vehicle.mass",
                        "the natural frequency √(c/m) underflows to 0",
                    ));
                }
                finite(
                    &format!("vehicle.{path}.suspension.damping"),
                    "d/m",
                    s_.damping / car.mass,
                )?;
            }
        }
    }
    Ok(())
}

impl Plan {
    /// The plan of `scenario` with the default options (cost limits enforced).
    pub fn new(scenario: &Scenario) -> Result<Self, Error> {
        Self::with_options(scenario, PlanOptions::default())
    }

    /// The plan of `scenario`. Errors are bad input (exit 2): [`Error::Invalid`] naming the
    /// field, or [`Error::Scenario`] naming a profile file and its field.
    pub fn with_options(scenario: &Scenario, options: PlanOptions) -> Result<Self, Error> {
        let s = scenario;
        washboard_scenario::traffic::check_each_class(s, check_derived, |e, class| match e {
            Error::Invalid(e) => Error::Invalid(washboard_scenario::traffic::under_class(e, class)),
            other => other,
        })?;
        let mut cost = Cost::default();
        let mut ring_samples = None;
        let study = match &s.study {
            StudySpec::Amplification => study_plans::amplification(s)?,
            StudySpec::Map { x, y, .. } => study_plans::map(s, x, y, &mut cost)?,
            StudySpec::SteadyState { .. } => study_plans::steady_state(s)?,
            StudySpec::HbValidation {
                x,
                y,
                harmonics,
                mhb_harmonics,
            } => study_plans::hb_validation(s, x, y, *harmonics, *mhb_harmonics, &mut cost)?,
            StudySpec::Multipass {
                vehicles,
                snapshot_every,
                passes_per_vehicle,
                ..
            } => {
                let (plan, ring) = study_plans::multipass(
                    s,
                    *vehicles,
                    *snapshot_every,
                    *passes_per_vehicle,
                    options,
                    &mut cost,
                )?;
                ring_samples = Some(ring);
                plan
            }
            StudySpec::Stability(spec) => study_plans::stability(s, spec, options, &mut cost)?,
        };
        if !options.force {
            cost.check().map_err(Error::Invalid)?;
        }
        let canonical = identity::canonical(s, ring_samples.as_deref());
        let id = identity::digest(&canonical);
        let mut study = study;
        if let StudyPlan::Multipass(m) = &mut study {
            m.resume_identity = identity::resume_identity(&canonical);
        }
        Ok(Plan {
            scenario: s.clone(),
            groups: Groups::of(s),
            identity: id,
            cost,
            study,
        })
    }
}
