//! The solver settings and the harmonic-road quarter car a validated scenario resolves to: the
//! integrator options, the steady-state search settings, and the `steady_state` /
//! `hb_validation` studies' car on its analytic road (one extraction, read by the plan and by
//! the studies).

use washboard_error::Error;
use washboard_integrator::{Method, Options};
use washboard_passage::{Passage, PassageMode};
use washboard_road::HarmonicRoad;
use washboard_scenario::{ProfileSpec, Scenario, SolverMethod, SolverSpec, VehicleSpec};
use washboard_vehicle::QuarterCar;
use washboard_vehicle::hybrid::SteadySettings;

/// Integrator options from the scenario's solver settings (`auto` and `exact` use Dopri5 here:
/// the analytic road has no knots).
pub fn integrator_options(solver: &SolverSpec) -> Options {
    let method = match solver.method {
        SolverMethod::Dop853 => Method::Dop853,
        SolverMethod::Auto | SolverMethod::Exact | SolverMethod::Dopri5 => Method::Dopri5,
    };
    Options::default()
        .with_method(method)
        .with_tolerances(solver.rtol, solver.atol)
}

/// Steady-state search settings from the scenario's solver settings.
pub fn steady_settings(solver: &SolverSpec) -> SteadySettings {
    SteadySettings {
        tol: solver.steady_tol,
        max_periods: solver.max_laps,
        give_up_early: false,
    }
}

/// The harmonic road and quarter car of a validated `steady_state`/`hb_validation` scenario.
pub fn quarter_car_on_harmonic_road(s: &Scenario) -> Result<(QuarterCar, HarmonicRoad), Error> {
    let VehicleSpec::QuarterCar { car, .. } = s.vehicle else {
        return Err(Error::Needs {
            what: "the study".into(),
            needs: "a quarter car",
        });
    };
    let ProfileSpec::Harmonic {
        wavelength,
        amplitude,
        phase,
    } = s.road.profile
    else {
        return Err(Error::Needs {
            what: "the study".into(),
            needs: "a harmonic road",
        });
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

/// The stiffness test of the first vehicle's periodic search, made here
/// ([`Passage::check_stiffness`]) where a periodic search runs (`solver.passage` periodic or
/// auto; a transient passage makes none), so that `check` refuses what `run` would.
pub(crate) fn check_stiffness(passage: &Passage, solver: &SolverSpec) -> Result<(), String> {
    match crate::multipass::passage_mode(solver) {
        PassageMode::Transient { .. } => Ok(()),
        _ => passage.check_stiffness().map_err(|e| e.to_string()),
    }
}
