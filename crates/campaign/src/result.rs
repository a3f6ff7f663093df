//! The typed result of a multipass campaign: the numerical cascade, the per-pass records, the
//! short-wave report and the analytic predictions beside it.

use super::metrics::{PassMetrics, RoadMetrics};
use super::stop::{self, Stopped};
use super::{CampaignState, PassRecord, PredictionError};
use num_complex::Complex64;
use washboard_error::Error;
use washboard_harmonic::hb1::QuarterCarGroups;
use washboard_harmonic::mhb::{CascadeConfig, HbOrder, MhbConfig, predict_cascade};
use washboard_harmonic::{CascadeTables, linear_cascade};
use washboard_plan::pass_theory;
use washboard_plan::{MultipassPlan, ShortWave};
use washboard_road::Ring;
use washboard_scenario::VehicleSpec;
use washboard_spectrum::{Harmonic, PassChange};

/// An analytic prediction of the cascade, or the reason it is not available.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// `linear`, `hb1` or `mhb`.
    pub name: &'static str,
    /// Amplitude and phase tables (rows 0..=K, normalised like the numerical ones), or why not.
    pub result: Result<CascadeTables, PredictionError>,
}

/// How the campaign was computed, for the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Numerics {
    /// What drove the passages, in words.
    pub driver: &'static str,
    /// True with a tyre contact patch, false for point contact (cell means).
    pub patch: bool,
    /// Length of the load window [m] (the patch, or one cell).
    pub load_window: f64,
    /// Ring samples N.
    pub samples: usize,
    /// Sample spacing Δx [m].
    pub spacing: f64,
    /// Steps over all recorded laps.
    pub total_steps: usize,
    /// Events over all recorded laps.
    pub total_events: usize,
    /// Largest steady-state residual.
    pub max_residual: f64,
    /// Pieces per half knot interval of the exact path's event search (`None` on the general
    /// integrator; above 1 at very low speed or coarse sampling, see `washboard_vehicle::exact`).
    pub exact_subintervals: Option<usize>,
}

/// Why a multipass run failed, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFailure {
    /// The error, as the CLI prints it.
    pub reason: String,
    /// The vehicle whose passage failed (1-based).
    pub failed_vehicle: usize,
    /// The last vehicle whose passage was done (0: none).
    pub last_good_vehicle: usize,
}

/// Everything a multipass campaign computes.
#[derive(Debug, Clone, PartialEq)]
pub struct MultipassResult {
    /// Vehicles K.
    pub vehicles: usize,
    /// Speed v [m/s].
    pub speed: f64,
    /// The vehicle's class name (its type).
    pub class: String,
    /// Harmonics H.
    pub harmonics: usize,
    /// `amplitudes[k][j − 1]`: harmonic j after k vehicles over the initial base amplitude.
    pub amplitudes: Vec<Vec<f64>>,
    /// `phases[k][j − 1]` [rad].
    pub phases: Vec<Vec<f64>>,
    /// Measured V and Δε of the base harmonic each passage.
    pub per_pass: Vec<PassChange>,
    /// The short-wave report (`None` when it cannot be computed; a warning says why).
    pub short_wave: Option<ShortWave>,
    /// Per-vehicle records.
    pub passes: Vec<PassRecord>,
    /// Vehicles whose wheel would lift off.
    pub lift_off_vehicles: Vec<usize>,
    /// Vehicles whose passage was transient (`solver.passage`), in order.
    pub transient_vehicles: Vec<usize>,
    /// Why the run stopped before its planned vehicles (`None` for a run that finished or was
    /// stopped by `study.stop`): the result then holds the vehicles done before the failure.
    pub failure: Option<RunFailure>,
    /// The `study.stop.iri` threshold [m/km], where one is given.
    pub stop_iri: Option<f64>,
    /// The analytic predictions.
    pub predictions: Vec<Prediction>,
    /// How it was computed.
    pub numerics: Numerics,
    /// The final road.
    pub road: Ring,
    /// Warnings (also in the summary).
    pub warnings: Vec<String>,
    /// The initial road's metrics.
    pub initial_metrics: RoadMetrics,
    /// Per-vehicle metrics (`metrics[k − 1]` after vehicle k).
    pub metrics: Vec<PassMetrics>,
    /// Centre spatial frequencies [cycles/m] of the third-octave bands of the metrics.
    pub band_centres: Vec<f64>,
    /// The road after every `study.snapshot_every`-th vehicle: (vehicle, samples).
    pub snapshots: Vec<(usize, Vec<f64>)>,
    /// `study.snapshot_every` (`None`: no `roads.csv`).
    pub snapshot_every: Option<usize>,
    /// The initial road.
    pub initial_road: Ring,
    /// Why the run ended before `study.vehicles` (`study.stop`), if it did.
    pub stopped: Option<Stopped>,
    /// The vehicles the scenario asked for (`vehicles` is those driven).
    pub planned_vehicles: usize,
    /// True when `passes.csv` carries the flight columns: unilateral contact with wheels, or
    /// with a flight in some pass (a run without either keeps today's columns).
    pub flight_columns: bool,
    /// The traffic's classes and the sequence driven (`None` without `traffic`).
    pub traffic: Option<super::fleet::TrafficResult>,
    /// How the loads deformed the road: load basis, decay, pass scaling and the settlement.
    pub deposition: super::deposition::DepositionReport,
}

fn predictions(plan: &MultipassPlan, initial: &[Harmonic], vehicles: usize) -> Vec<Prediction> {
    let harmonics = plan.harmonics;
    let Some(p) = plan.linear_p else {
        return vec![Prediction {
            name: "hb1",
            result: Err(PredictionError::PowerLaw),
        }];
    };
    if plan.deposition.decay != 1.0 {
        return vec![Prediction {
            name: "hb1",
            result: Err(PredictionError::Decay),
        }];
    }
    if !plan.laws.is_none() {
        return law_predictions(plan, p, initial, vehicles);
    }
    // A scaled step (loads held over M passes) is the linear law with the factor M·p: the
    // predictions are those of the step the campaign takes, so they measure the vehicle model,
    // not the scaling (whose error against M = 1 is estimated in `plan.scaling`). On the total
    // load the linear law adds the uniform settlement −p·Σ S_w only, which no harmonic holds.
    let p = p * plan.passes_per_vehicle as f64;
    let mut out = Vec::new();
    let a = plan.patch.length();
    let omega_w = plan.ring.wavenumber();
    let base = initial[0].amplitude;
    // The per-pass transfers of the one linear theory (washboard_plan::pass_theory): what the
    // wheel sees (the patch; 1 for point contact) times the load window (the patch, or the
    // sample's cell for point contact), each where it acts.
    let dx = plan.ring.spacing();
    let per_harmonic = |f: &dyn Fn(f64) -> f64| -> Vec<f64> {
        (0..=harmonics).map(|j| f(j as f64 * omega_w)).collect()
    };
    let seen = per_harmonic(&|k| pass_theory::seen_factor(k, a));
    let load = per_harmonic(&|k| pass_theory::load_factor(k, a, dx));
    // Linear frequency response, harmonic by harmonic (exact for a linear vehicle).
    if plan.vehicle.is_linear() {
        let coefficients: Vec<Complex64> = initial.iter().map(|h| h.coefficient).collect();
        let result = plan
            .linear
            .clone()
            .map_err(PredictionError::from)
            .and_then(|lin| {
                linear_cascade(
                    &lin,
                    plan.speed,
                    omega_w,
                    p,
                    &seen,
                    &load,
                    &coefficients,
                    vehicles,
                    base,
                )
                .map_err(PredictionError::from)
            });
        out.push(Prediction {
            name: "linear",
            result,
        });
    }
    // Harmonic balance solves the paper's lumped quarter car (no wheel): omitted with a wheel.
    if let VehicleSpec::QuarterCar {
        car, wheel: None, ..
    } = &plan.vehicle
        && car.suspension.cubic_stiffness == 0.0
    {
        let groups = QuarterCarGroups::from_physical(car, plan.speed, omega_w, base)
            .map_err(PredictionError::from);
        let initial_u: Vec<Complex64> = std::iter::once(Complex64::new(0.0, 0.0))
            .chain(initial.iter().map(|h| 2.0 * h.coefficient / base))
            .collect();
        for (name, order) in [
            ("hb1", HbOrder::First),
            ("mhb", HbOrder::Multi(MhbConfig::new(harmonics))),
        ] {
            let result = groups.clone().and_then(|groups| {
                let config = CascadeConfig {
                    groups,
                    p_hat: p * car.suspension.stiffness,
                    vehicles,
                    harmonics,
                    order,
                    seen_transfer: Some(seen.clone()),
                    load_transfer: Some(load.clone()),
                    initial: Some(initial_u.clone()),
                };
                predict_cascade(&config)
                    .map(|c| (c.amplitudes, c.phases))
                    .map_err(PredictionError::from)
            });
            out.push(Prediction { name, result });
        }
    }
    if out.is_empty() {
        out.push(Prediction {
            name: "hb1",
            result: Err(PredictionError::NoModel),
        });
    }
    out
}

/// The predictions with road laws: the linear cascade of the pass theory with relaxation and
/// transport (`washboard_plan::pass_theory`; a step of M passes with its loads held: the law's
/// factor, the transport's mobility and the diffusivity times M), which assumes the slope
/// limit inactive; none with hardening (its factor changes every pass, as the decay's) and no
/// harmonic-balance cascade (they model the vertical law alone).
fn law_predictions(
    plan: &MultipassPlan,
    p: f64,
    initial: &[Harmonic],
    vehicles: usize,
) -> Vec<Prediction> {
    let no_hb = Prediction {
        name: "hb1",
        result: Err(PredictionError::VerticalLawOnly),
    };
    if plan.laws.hardening.is_some() {
        return vec![
            Prediction {
                name: "linear",
                result: Err(PredictionError::Hardening),
            },
            no_hb,
        ];
    }
    if !plan.vehicle.is_linear() {
        return vec![no_hb];
    }
    let m = plan.passes_per_vehicle;
    let result = plan
        .linear
        .clone()
        .map_err(PredictionError::from)
        .and_then(|lin| {
            let mut theory = washboard_plan::pass_theory::PassTheory::single(
                &lin,
                plan.speed,
                plan.patch.length(),
                p * m as f64,
                plan.ring.spacing(),
            )
            .with_diffusivity(plan.laws.step_diffusivity(m))
            .with_envelope(plan.envelope * m as f64);
            theory.classes[0].transport = plan.laws.step_transport(m).flux_per_load();
            let base = initial[0].amplitude;
            let omega_w = plan.ring.wavenumber();
            let mut amps = vec![Vec::with_capacity(initial.len()); vehicles + 1];
            let mut phases = vec![Vec::with_capacity(initial.len()); vehicles + 1];
            for (j, h) in initial.iter().enumerate() {
                let factor = theory.factor_at(0, plan.speed, (j + 1) as f64 * omega_w)?;
                let mut u = h.coefficient;
                for k in 0..=vehicles {
                    amps[k].push(2.0 * u.norm() / base);
                    phases[k].push(u.arg());
                    u *= factor;
                }
            }
            Ok((amps, phases))
        });
    vec![
        Prediction {
            name: "linear",
            result,
        },
        no_hb,
    ]
}

/// The warning for passages accepted with their periodicity residual stalled at its round-off
/// floor above the tolerance (each record holds its residual, so a resumed run says the same).
/// The periodic passages accepted above the tolerance (a transient passage's residual is its
/// recorded lap's own change of state, not a periodicity residual: it is left out).
fn stalled_warning(passes: &[PassRecord], tol: f64) -> Option<String> {
    let stalled: Vec<&PassRecord> = passes
        .iter()
        .filter(|p| !p.transient && p.residual > tol)
        .collect();
    let worst = stalled
        .iter()
        .max_by(|a, b| a.residual.total_cmp(&b.residual))?;
    let list: Vec<usize> = stalled.iter().take(10).map(|p| p.vehicle).collect();
    Some(format!(
        "{} of {} passages were accepted with the periodicity residual stalled at its round-off floor above solver.steady_tol = {tol:e} (vehicles {list:?}{}; largest {:.3e} at vehicle {})",
        stalled.len(),
        passes.len(),
        if stalled.len() > 10 { ", ..." } else { "" },
        worst.residual,
        worst.vehicle
    ))
}

/// The result of a finished campaign state.
pub fn compute(
    plan: &MultipassPlan,
    state: CampaignState,
    initial_metrics: RoadMetrics,
    band_centres: Vec<f64>,
) -> Result<MultipassResult, Error> {
    let stopped = stop::crossed(&plan.stop, &state);
    let mut warnings = plan.road_warnings.clone();
    if plan.stop.is_empty()
        && let Some(k) = stop::first_large_growth(&state)
    {
        warnings.push(stop::growth_warning(k, stop::amplitude_ratio(&state, k)));
    }
    let CampaignState {
        ring,
        tracker,
        passes,
        metrics,
        snapshots,
        ..
    } = state;
    let vehicles = passes.len();
    let lift_off: Vec<usize> = passes
        .iter()
        .filter(|p| p.lift_off())
        .map(|p| p.vehicle)
        .collect();
    let flights: Vec<usize> = passes
        .iter()
        .filter(|p| p.flights > 0)
        .map(|p| p.vehicle)
        .collect();
    if !flights.is_empty() {
        warnings.push(format!(
            "{} of {} passages lift the wheel off the road and it flies (vehicles {:?}{}): the road receives nothing in flight (unilateral contact)",
            flights.len(),
            passes.len(),
            &flights[..flights.len().min(10)],
            if flights.len() > 10 { ", ..." } else { "" }
        ));
    } else if !lift_off.is_empty() {
        warnings.push(format!(
            "{} of {} passages lift the wheel off the road (vehicles {:?}{}): the linear law is outside its validity there",
            lift_off.len(),
            passes.len(),
            &lift_off[..lift_off.len().min(10)],
            if lift_off.len() > 10 { ", ..." } else { "" }
        ));
    }
    let transient: Vec<usize> = passes
        .iter()
        .filter(|p| p.transient)
        .map(|p| p.vehicle)
        .collect();
    if !transient.is_empty()
        && !matches!(
            plan.passage_mode,
            washboard_passage::PassageMode::Transient { .. }
        )
    {
        warnings.push(format!(
            "{} of {} passages found no periodic lap (within solver.max_laps, or sooner where the residuals showed none would come) and recorded a transient passage (vehicles {:?}{}): the vehicle's motion does not settle on this road (solver.passage = \"auto\"; see passes.csv's `transient` column)",
            transient.len(),
            passes.len(),
            &transient[..transient.len().min(10)],
            if transient.len() > 10 { ", ..." } else { "" }
        ));
    }
    warnings.extend(stalled_warning(&passes, plan.passage.config().steady.tol));
    warnings.extend(super::deposition::clamped_warning(&passes, plan.ring.len()));
    if let Some(w) = plan
        .scaling
        .as_ref()
        .and_then(washboard_plan::scaling::warning)
    {
        warnings.push(w);
    }
    let deposition = super::deposition::report(plan, &passes, &metrics);
    let amplitudes = tracker.amplitude_table()?;
    let phases = tracker.phase_table();
    let per_pass = tracker.per_pass(1)?;
    let short_wave = match &plan.short_wave {
        Ok(s) => {
            if s.at_nyquist && s.max_growth_factor > 1.0 {
                warnings.push(format!(
                    "the linear per-pass growth factor peaks at the Nyquist wavenumber ({:.6}): sample-scale noise grows every passage and the cascade depends on samples_per_wavelength; set vehicle.contact_length to a realistic tyre patch",
                    s.max_growth_factor
                ));
            }
            Some(*s)
        }
        Err(reason) => {
            warnings.push(format!("the short-wave report is omitted: {reason}"));
            None
        }
    };
    let predictions = match &plan.fleet {
        // One class at one fixed speed is one vehicle: the one-vehicle predictions hold.
        Some(f) if !f.is_one_vehicle() => {
            super::fleet::predictions(plan, f, &tracker.rows()[0], vehicles)
        }
        _ => predictions(plan, &tracker.rows()[0], vehicles),
    };
    let config = plan.passage.config();
    let numerics = Numerics {
        driver: plan.passage.describe(),
        patch: plan.patch.length() > 0.0,
        load_window: 2.0 * config.half_width(),
        samples: config.samples,
        spacing: config.spacing,
        total_steps: passes.iter().map(|p| p.steps).sum(),
        total_events: passes.iter().map(|p| p.events).sum(),
        max_residual: passes.iter().map(|p| p.residual).fold(0.0, f64::max),
        exact_subintervals: plan.passage.exact_subintervals(),
    };
    let flight_columns = config.contact == washboard_vehicle::ContactLaw::Unilateral
        && (plan.vehicle.has_wheels() || !flights.is_empty());
    Ok(MultipassResult {
        vehicles,
        planned_vehicles: plan.vehicles,
        flight_columns,
        snapshots,
        snapshot_every: plan.snapshot_every,
        initial_road: plan.ring.clone(),
        stopped,
        speed: plan.speed,
        class: match plan.vehicle {
            VehicleSpec::QuarterCar { .. } => "quarter_car".into(),
            VehicleSpec::HalfCar { .. } => "half_car".into(),
        },
        harmonics: plan.harmonics,
        amplitudes,
        phases,
        per_pass,
        short_wave,
        passes,
        lift_off_vehicles: lift_off,
        transient_vehicles: transient,
        failure: None,
        stop_iri: plan.stop.iri,
        predictions,
        numerics,
        road: ring,
        warnings,
        initial_metrics,
        metrics,
        band_centres,
        traffic: plan
            .fleet
            .as_ref()
            .map(|f| super::fleet::summary(f, vehicles)),
        deposition,
    })
}
