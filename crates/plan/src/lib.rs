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
pub mod ring;
pub mod road_laws;
pub mod scales;
pub mod scaling;
pub mod solver;
pub mod stability;
pub mod traffic;

pub use cost::{Cost, CostItem};
pub use multipass::{MultipassPlan, ShortWave};

use washboard_error::{Error, ScenarioError};
use washboard_harmonic::linear::LinearVehicle;
use washboard_road::HarmonicRoad;
use washboard_scenario::groups::{Groups, OperatingPoint, set_group};
use washboard_scenario::{DeformationSpec, ProfileSpec, Scenario, StudySpec, VehicleSpec};

/// How a plan is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PlanOptions {
    /// Build the plan even where the cost estimate exceeds its limit (`--force`).
    pub force: bool,
}

/// What each study runs on.
#[derive(Debug, Clone)]
pub enum StudyPlan {
    /// `amplification`: the linear vehicle and p [m/N].
    Amplification {
        /// The (validated linear) vehicle.
        linear: LinearVehicle,
        /// Deformation factor p [m/N].
        p: f64,
    },
    /// `map`: the base linear vehicle and p [m/N] (axes checked).
    Map {
        /// Deformation factor p [m/N].
        p: f64,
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

fn linear_p(s: &Scenario) -> Result<f64, Error> {
    match s.deformation {
        DeformationSpec::Linear { p } => Ok(p),
        DeformationSpec::Power { .. } => Err(invalid(
            "deformation.law",
            format!(
                "`{}` needs the linear deformation law Δu = p·N (V and Δε are not defined for a power law)",
                s.study.kind()
            ),
        )),
    }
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
            StudySpec::Amplification => {
                let linear = linear_vehicle(&s.vehicle)?;
                // The one passage must have a finite response: an undamped car excited exactly
                // at a natural frequency has none (bad input for this study, not a failed run).
                linear
                    .passage_gain(s.speed, s.road.wavenumber())
                    .map_err(|e| invalid("speed", e.to_string()))?;
                StudyPlan::Amplification {
                    linear,
                    p: linear_p(s)?,
                }
            }
            StudySpec::Map { x, y, .. } => {
                let p = linear_p(s)?;
                let base = OperatingPoint::of(s);
                linear_vehicle(&base.vehicle)?;
                if x.group == y.group {
                    return Err(invalid(
                        "study.y.group",
                        "the two axes must vary different groups",
                    ));
                }
                for (axis, path) in [(x, "study.x"), (y, "study.y")] {
                    for v in axis.values() {
                        set_group(&mut base.clone(), axis.group, v)
                            .map_err(|e| invalid(path, e.message))?;
                    }
                }
                cost.push(
                    "study.x.n",
                    "map grid points (x.n · y.n)",
                    x.n as u128 * y.n as u128,
                    cost::MAP_POINTS_MAX,
                );
                StudyPlan::Map { p }
            }
            StudySpec::SteadyState { .. } => {
                let (car, road) = harmonic_quarter_car(s)?;
                StudyPlan::SteadyState { car, road }
            }
            StudySpec::HbValidation {
                x,
                y,
                harmonics,
                mhb_harmonics,
            } => {
                let (car, road) = harmonic_quarter_car(s)?;
                if x.group == y.group {
                    return Err(invalid(
                        "study.y.group",
                        "the two axes must vary different groups",
                    ));
                }
                for (axis, path) in [(x, "study.x"), (y, "study.y")] {
                    for v in axis.values() {
                        washboard_scenario::groups::set_quarter_group(
                            &mut car.clone(),
                            &mut s.speed.clone(),
                            &road,
                            axis.group,
                            v,
                        )
                        .map_err(|e| invalid(path, e.message))?;
                    }
                }
                cost.push(
                    "study.x.n",
                    "grid points × harmonics (x.n · y.n · (harmonics + mhb_harmonics))",
                    x.n as u128 * y.n as u128 * (harmonics + mhb_harmonics) as u128,
                    cost::VALIDATION_WORK_MAX,
                );
                StudyPlan::HbValidation { car, road }
            }
            StudySpec::Multipass {
                vehicles,
                snapshot_every,
                passes_per_vehicle,
                ..
            } => {
                let samples = s.road.samples() as u128;
                cost.push(
                    "road.samples_per_wavelength",
                    "ring samples",
                    samples,
                    cost::RING_SAMPLES_MAX,
                );
                if let Some(every) = snapshot_every {
                    cost.push(
                        "study.snapshot_every",
                        "road snapshots × ring samples (held in memory)",
                        samples * (*vehicles / every + 1) as u128,
                        cost::SNAPSHOT_SAMPLES_MAX,
                    );
                }
                if s.deposition.decay != 1.0 {
                    cost.push(
                        "study.passes_per_vehicle",
                        "represented passes whose decay factors are summed (vehicles × passes_per_vehicle)",
                        *vehicles as u128 * *passes_per_vehicle as u128,
                        cost::DECAY_TERMS_MAX,
                    );
                }
                if !options.force {
                    cost.check().map_err(Error::Invalid)?;
                }
                let plan = MultipassPlan::new(s)?;
                // The exact path splits each half knot interval where it is long against the
                // car's periods (very low speed, very long waves): each piece is a sub-step.
                let pieces = match &plan.fleet {
                    Some(fleet) => fleet.pieces(),
                    None => plan.passage.exact_subintervals().unwrap_or(1),
                } as u128;
                cost.push(
                    if pieces > 1 {
                        "speed"
                    } else {
                        "study.vehicles"
                    },
                    "ring samples × sub-steps per sample × vehicles",
                    samples * pieces * *vehicles as u128,
                    cost::PASS_WORK_MAX,
                );
                ring_samples = Some(plan.ring.snapshot());
                StudyPlan::Multipass(Box::new(plan))
            }
            StudySpec::Stability(spec) => {
                let classes = s.traffic.as_ref().map_or(1, |t| t.classes.len());
                let wavelengths = match spec.wavelengths {
                    Some(band) => band.n,
                    None => s.road.samples() / 2,
                };
                cost.push(
                    "study.speed.n",
                    "speeds × wavelengths × classes",
                    spec.speed.n as u128 * wavelengths as u128 * classes as u128,
                    cost::STABILITY_POINTS_MAX,
                );
                if !options.force {
                    cost.check().map_err(Error::Invalid)?;
                }
                StudyPlan::Stability(Box::new(stability::StabilityPlan::new(s, spec)?))
            }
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
