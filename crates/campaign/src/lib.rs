//! The pass loop as an object: a [`Campaign`] drives the vehicles of a [`MultipassPlan`] one
//! after another over the road ring.
//!
//! Its serialisable state ([`CampaignState`]: ring, tracker, warm start, pass records) is kept
//! apart from its reusable working buffers (the road as the wheel sees it, the patch's FFT
//! buffers, the wheel's spline refitted in place, the passage's lap workspace, the FFT analyser
//! and the metrics' calculators), sized once or by the first passage; the state's per-pass rows
//! are reserved for every remaining vehicle when the campaign starts, so after the first
//! passage a pass allocates nothing on the exact path (the general integrator still allocates
//! its solution and sample lists per lap). [`Campaign::pass`] drives one vehicle,
//! [`Campaign::run`] all remaining ones and reports to an [`Observer`] (progress bar, warnings,
//! checkpoints — written by the `washboard-outputs` crate, opt-in from the library, always on in the CLI).
//!
//! Per passage:
//! 1. the wheel sees the ring through the tyre contact patch (a moving average over the patch,
//!    exact as `sinc(k a/2)` on the ring's Fourier coefficients), interpolated by a periodic C²
//!    cubic spline;
//! 2. the passage ([`washboard_passage`]) runs laps until the lap start repeats (warm start from
//!    the previous vehicle's periodic state) and records one lap's loads;
//! 3. the deposition adds the law's `Δu(N)` at every sample, on the dynamic or the total load,
//!    with the decay and the pass scaling of the vehicle's pass number;
//! 4. the new road is analysed (harmonic j of the base wavenumber is FFT bin `j·n_w`).

pub mod contact;
pub mod deposition;
pub mod fleet;
pub mod laws;
pub mod metrics;
mod observer;
mod prediction_error;
pub mod progress;
pub mod result;
pub mod stop;

pub use observer::{Observer, Observers, ProgressObserver};
pub use prediction_error::PredictionError;
pub use result::{MultipassResult, Numerics, Prediction, RunFailure};

/// A campaign that stopped on an error: the error, and the result of the vehicles done before
/// it (`None` when no vehicle was done or the result could not be formed).
#[derive(Debug)]
pub struct Failed {
    /// Why the run stopped.
    pub error: Error,
    /// What it computed before (its [`MultipassResult::failure`] set).
    pub partial: Option<Box<MultipassResult>>,
}

use metrics::{MetricsWork, PassMetrics, RoadMetrics};
use serde::{Deserialize, Serialize};
use washboard_error::Error;
use washboard_passage::{Lap, PassageKind, PassageWork, WarmStart};
use washboard_plan::MultipassPlan;
use washboard_road::{PatchWork, PeriodicCubicSpline, Ring};
use washboard_spectrum::{Analyser, Analysis, Harmonic, Tracker};

/// What one passage reports besides its loads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassRecord {
    /// Vehicle number k (1-based).
    pub vehicle: usize,
    /// Run-in laps until the lap start repeated.
    pub laps: usize,
    /// Relative residual of the periodic state.
    pub residual: f64,
    /// Integration steps (exact path: half-interval sub-steps) of the recorded lap.
    pub steps: usize,
    /// Mode switches (events) of the recorded lap.
    pub events: usize,
    /// Dynamic load coefficient [-]: the spread of the window-mean loads over the static wheel
    /// load, the largest over the wheels (the same definition on every path, see
    /// [`washboard_passage::lap`]).
    pub dynamic_load_coefficient: f64,
    /// Smallest total contact force (static load minus the largest window-mean tension) over
    /// the lap and the wheels [N]; below zero the wheel would lift off.
    pub min_contact_force: f64,
    /// Fraction of the road's variance outside the mean and the tracked harmonics [-].
    pub untracked_fraction: f64,
    /// Samples whose total load was negative (a glued wheel pulling the road) and was set to
    /// zero by `deformation.load = "total"` (see [`washboard_road::deposition`]); left out of
    /// the checkpoint rows and the summary while 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub clamped_loads: usize,
    /// Flights (lift-offs) of the recorded lap, summed over the wheels (unilateral contact;
    /// absent from a checkpoint while 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub flights: usize,
    /// Smallest fraction of the lap a wheel spends on the road [-] (1 without flights).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub contact_fraction: f64,
    /// Longest flight of any wheel in the lap [s] (0 without flights).
    #[serde(default, skip_serializing_if = "is_zero_f64")]
    pub longest_flight: f64,
    /// True where the passage recorded was transient (`solver.passage`: no periodic lap, or
    /// transient asked for); absent from a checkpoint while false.
    #[serde(default, skip_serializing_if = "is_false")]
    pub transient: bool,
}

fn is_false(v: &bool) -> bool {
    !*v
}

fn is_zero(v: &usize) -> bool {
    *v == 0
}

fn is_zero_f64(v: &f64) -> bool {
    *v == 0.0
}

fn one() -> f64 {
    1.0
}

fn is_one(v: &f64) -> bool {
    *v == 1.0
}

impl PassRecord {
    /// True when a wheel left the road (a flight under unilateral contact) or the glued
    /// contact's total force fell below zero (where it would have lifted off).
    pub fn lift_off(&self) -> bool {
        self.min_contact_force < 0.0 || self.flights > 0
    }
}

/// The resumable state of a campaign after some passages.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignState {
    /// The road after the last finished passage.
    pub ring: Ring,
    /// The tracked harmonics: row 0 the initial road, row k after vehicle k.
    pub tracker: Tracker,
    /// Warm start per traffic class (one slot without traffic): the periodic state the last
    /// vehicle of that class left (`None` before its first; see [`MultipassPlan::classes`]).
    pub warm: Vec<Option<WarmStart>>,
    /// Per-passage records.
    pub passes: Vec<PassRecord>,
    /// Per-passage metrics (`metrics[k − 1]` after vehicle k).
    pub metrics: Vec<PassMetrics>,
    /// The road after every `study.snapshot_every`-th vehicle: (vehicle, samples).
    pub snapshots: Vec<(usize, Vec<f64>)>,
    /// The accumulated settlement S_i of every sample (`deformation.hardening`; `None` without).
    pub settled: Option<washboard_road::HardeningState>,
}

/// Why a lap that did not close failed, from the passages so far: the events per lap and the
/// untracked fraction, and the cure for a road roughened at the sample scale (empty for other
/// failures).
fn not_periodic_diagnosis(
    source: &washboard_passage::PassageError,
    passes: &[PassRecord],
    plan: &MultipassPlan,
) -> String {
    use washboard_passage::PassageError;
    use washboard_vehicle::VehicleError;
    if !matches!(
        source,
        PassageError::Vehicle(VehicleError::NotPeriodic { .. })
    ) {
        return String::new();
    }
    let mut message = String::new();
    if let (Some(first), Some(last)) = (passes.first(), passes.last()) {
        message.push_str(&format!(
            "; events per lap {} → {} and untracked fraction {:.3e} → {:.3e} over vehicles {} → {}",
            first.events,
            last.events,
            first.untracked_fraction,
            last.untracked_fraction,
            first.vehicle,
            last.vehicle
        ));
    }
    if plan.patch.length() == 0.0 {
        message.push_str("; rising numbers mean a road roughened at the sample scale: set vehicle.contact_length to a tyre patch");
    }
    message
}

/// Buffers reused by every passage (allocated once, or sized by the first passage), and the
/// storage of the state's per-pass rows reserved for every remaining vehicle: after the first
/// passage a pass allocates nothing on the exact path (`tests/campaign_alloc.rs`).
struct Work {
    /// The road as the wheel sees it (through the patch, or the rigid wheel's envelope).
    seen: Vec<f64>,
    /// The rigid wheel's envelope, contacts and relocated loads (empty for the patch).
    rigid: contact::RigidWheelWork,
    /// The contact patch's FFT buffers.
    patch: PatchWork,
    /// The wheel's spline of `seen`, refitted in place each passage (`None` before the first).
    spline: Option<PeriodicCubicSpline>,
    /// The passage's lap buffers.
    passage: PassageWork,
    /// The last passage's lap (its loads' storage reused).
    lap: Lap,
    /// The FFT analyser and its buffers.
    analyser: Analyser,
    /// The last analysis of the road (its harmonics' storage reused).
    analysis: Analysis,
    /// The per-pass metrics' calculators.
    metrics: MetricsWork,
    /// The passage of a pass whose class has a speed distribution (built per pass).
    speed_passage: Option<washboard_passage::Passage>,
    /// Tracker rows for the remaining vehicles, each with room for the tracked harmonics
    /// (reserved with the records; a row moves into the tracker at its passage).
    rows: Vec<Vec<Harmonic>>,
    /// Band PSD rows for the remaining vehicles' metrics, each with room for every band.
    bands: Vec<Vec<Option<f64>>>,
    /// The road laws' buffers (relaxation engine, compression loads, increments).
    laws: laws::LawWork,
}

/// A multipass campaign: the plan, the state and the working buffers.
pub struct Campaign<'p> {
    plan: &'p MultipassPlan,
    state: CampaignState,
    work: Work,
    initial_metrics: RoadMetrics,
    band_centres: Vec<f64>,
}

impl<'p> Campaign<'p> {
    /// A fresh campaign on the plan's initial road.
    pub fn new(plan: &'p MultipassPlan) -> Result<Self, Error> {
        let mut tracker = Tracker::new(plan.harmonics);
        tracker.push(plan.initial.clone())?;
        let state = CampaignState {
            ring: plan.ring.clone(),
            tracker,
            warm: vec![None; plan.classes()],
            passes: Vec::new(),
            metrics: Vec::new(),
            snapshots: Vec::new(),
            settled: plan
                .laws
                .hardening
                .map(|_| washboard_road::HardeningState::new(plan.ring.len())),
        };
        Self::from_state(plan, state)
    }

    /// A campaign continuing from `state` (e.g. a checkpoint checked by
    /// `washboard_outputs::checkpoint::load`).
    pub fn from_state(plan: &'p MultipassPlan, state: CampaignState) -> Result<Self, Error> {
        let mut state = state;
        // The records of the remaining vehicles, reserved once (no regrowth in the pass loop).
        let remaining = plan.vehicles.saturating_sub(state.passes.len());
        state.passes.reserve(remaining);
        state.metrics.reserve(remaining);
        state.tracker.reserve(remaining);
        let analyser = Analyser::new(plan.ring.len(), plan.ring_wavelengths)?;
        let initial = plan.ring.samples();
        let mut metrics = MetricsWork::new(
            initial,
            plan.ring.spacing(),
            (plan.ring.wavelength(), plan.ring.ring_wavelengths()),
            &plan.passage.static_loads(),
        )?;
        let initial_metrics = metrics.road(initial)?;
        let band_centres = metrics.band_centres(initial)?;
        let rows = (0..remaining)
            .map(|_| Vec::with_capacity(plan.harmonics))
            .collect();
        let bands = (0..remaining)
            .map(|_| Vec::with_capacity(band_centres.len()))
            .collect();
        Ok(Self {
            plan,
            work: Work {
                seen: vec![0.0; plan.ring.len()],
                patch: PatchWork::default(),
                spline: None,
                passage: PassageWork::new(),
                lap: Lap::empty(),
                analyser,
                analysis: Analysis {
                    mean: 0.0,
                    harmonics: Vec::with_capacity(plan.harmonics),
                    variance: 0.0,
                    untracked_variance: 0.0,
                    untracked_fraction: 0.0,
                },
                metrics,
                speed_passage: None,
                rows,
                bands,
                laws: laws::LawWork::new(
                    plan.any_spectral_laws(),
                    plan.laws.transport.is_some(),
                    plan.laws.hardening.is_some(),
                    plan.ring.len(),
                    plan.ring.spacing(),
                    plan.any_rigid_wheel(),
                )?,
                rigid: contact::RigidWheelWork::new(if plan.any_rigid_wheel() {
                    plan.ring.len()
                } else {
                    0
                }),
            },
            state,
            initial_metrics,
            band_centres,
        })
    }

    /// The state so far.
    pub fn state(&self) -> &CampaignState {
        &self.state
    }

    /// The state, giving up the campaign.
    pub fn into_state(self) -> CampaignState {
        self.state
    }

    /// Vehicles driven so far.
    pub fn done(&self) -> usize {
        self.state.passes.len()
    }

    /// Drives the next vehicle and returns its record.
    pub fn pass(&mut self) -> Result<&PassRecord, Error> {
        let plan = self.plan;
        let vehicle = self.state.passes.len() + 1;
        let work = &mut self.work;
        let (passage, patch, class) = plan.vehicle_for(vehicle, &mut work.speed_passage)?;
        let seen = &mut work.seen;
        let rigid_wheel = plan.rigid_wheel_for(class);
        match rigid_wheel {
            Some(wheel) => work.rigid.see(wheel, self.state.ring.samples(), seen)?,
            None => seen.copy_from_slice(self.state.ring.samples()),
        }
        patch.apply_with(seen, &mut work.patch)?;
        let spline = match &mut work.spline {
            Some(spline) => {
                spline.refit(seen)?;
                spline
            }
            none => none.insert(PeriodicCubicSpline::new(seen, plan.ring.spacing())?),
        };
        let outcome = passage
            .lap_into(
                plan.passage_mode,
                spline,
                self.state.warm[class].as_ref(),
                &mut work.passage,
                &mut work.lap,
            )
            .map_err(|source| Error::Vehicle {
                vehicle,
                diagnosis: not_periodic_diagnosis(&source, &self.state.passes, plan),
                source,
            })?;
        let unilateral = passage.config().contact == washboard_vehicle::ContactLaw::Unilateral;
        let lap = &mut work.lap;
        // Loads or road increments overflow when the road has blown up over the passes (a growth
        // factor above 1 compounded far past any physical validity) or when the vehicle's forces
        // are out of range from the start: say which, with the cure, not only the sample.
        let deposition = plan.deposition_for(class);
        let (loads, envelope_flux) = match rigid_wheel {
            Some(_) => {
                let (moved, flux) = work.rigid.relocate(&deposition, &lap.loads, vehicle)?;
                (moved, Some(flux))
            }
            None => (lap.loads.as_slice(), None),
        };
        let deposited = laws::deposit(
            &deposition,
            plan.laws_for(class),
            plan.passes_per_vehicle,
            &mut self.state.ring,
            loads,
            vehicle,
            self.state.settled.as_mut(),
            envelope_flux,
            &mut work.laws,
        )
        .map_err(|e| {
                let growth = self
                    .state
                    .tracker
                    .rows()
                    .last()
                    .zip(self.state.tracker.rows().first())
                    .map_or(f64::NAN, |(last, first)| {
                        last[0].amplitude / first[0].amplitude
                    });
                let why = if growth > 1e6 {
                    format!("the road's base amplitude had grown {growth:.3e}-fold before this passage, beyond what f64 loads can hold; set study.stop (e.g. {{\"amplitude_ratio\": 100}}) or fewer study.vehicles")
                } else {
                    "the vehicle's forces on this road exceed the f64 range: check the suspension parameters, the road amplitude and the deformation factor p".to_string()
                };
                Error::Overflow {
                    vehicle,
                    source: e,
                    why,
                }
            })?;
        let analysis = &mut work.analysis;
        // The road's FFT, read by the harmonics and by the metrics' bands.
        let coefficients =
            work.analyser
                .analyse_keeping(self.state.ring.samples(), plan.harmonics, analysis)?;
        let mut row = work.rows.pop().unwrap_or_default();
        row.clear();
        row.extend_from_slice(&analysis.harmonics);
        self.state.tracker.push(row)?;
        let untracked_fraction = analysis.untracked_fraction;
        let bands = work.bands.pop().unwrap_or_default();
        let road = work
            .metrics
            .road_from(self.state.ring.samples(), Some(coefficients), bands)?;
        let mut contact = match &plan.fleet {
            Some(fleet) => {
                let static_total = fleet.classes[class].static_total;
                work.metrics.contact_with(&lap.loads, static_total)
            }
            None => work.metrics.contact(&lap.loads),
        };
        if unilateral {
            // the total force cannot fall below zero: the lifted fraction is the ring flown
            // over (constant speed: the time fraction in flight), the worst wheel's
            let flown = lap
                .contact
                .iter()
                .map(|c| 1.0 - c.contact_fraction)
                .fold(0.0, f64::max);
            if flown > 0.0 {
                contact.lift_off_fraction = flown;
            }
        }
        self.state.metrics.push(PassMetrics { road, contact });
        if plan
            .snapshot_every
            .is_some_and(|every| vehicle % every == 0)
        {
            self.state
                .snapshots
                .push((vehicle, self.state.ring.snapshot()));
        }
        let s = lap.stats;
        self.state.passes.push(PassRecord {
            vehicle,
            laps: s.laps,
            residual: s.residual,
            steps: s.steps,
            events: s.events,
            dynamic_load_coefficient: s.dynamic_load_coefficient,
            min_contact_force: s.min_contact_force,
            untracked_fraction,
            clamped_loads: deposited.clamped,
            flights: lap.contact.iter().map(|c| c.flights).sum(),
            contact_fraction: lap
                .contact
                .iter()
                .map(|c| c.contact_fraction)
                .fold(1.0, f64::min),
            longest_flight: lap
                .contact
                .iter()
                .map(|c| c.longest_flight)
                .fold(0.0, f64::max),
            transient: outcome.kind == PassageKind::Transient,
        });
        // The next vehicle of this class starts warm from this lap; the previous warm start
        // goes back to the lap's storage (a general path's state vectors are reused by a driver
        // that writes them in place).
        match &mut self.state.warm[class] {
            Some(warm) => std::mem::swap(warm, &mut lap.warm),
            none => *none = Some(lap.warm.clone()),
        }
        Ok(&self.state.passes[vehicle - 1])
    }

    /// Drives the remaining vehicles up to the plan's count, reporting to `observer`; the
    /// observer is always finished (also when a passage fails), so no finished passage is lost.
    pub fn run(&mut self, observer: &mut dyn Observer) -> Result<(), Error> {
        observer.started(self.done(), self.plan.vehicles);
        let looped = self.remaining(observer);
        let finished = observer.finished();
        looped?;
        finished
    }

    /// Why the campaign stopped before its last vehicle (`study.stop`), if it did.
    pub fn stopped(&self) -> Option<stop::Stopped> {
        stop::crossed(&self.plan.stop, &self.state)
    }

    fn remaining(&mut self, observer: &mut dyn Observer) -> Result<(), Error> {
        let mut warned_growth = stop::first_large_growth(&self.state).is_some();
        // Whether a finished pass lifted off (a resumed run's included), kept as the passes go
        // rather than searched for before each.
        let mut lifted_off = self.state.passes.iter().any(PassRecord::lift_off);
        let unilateral =
            self.plan.passage.config().contact == washboard_vehicle::ContactLaw::Unilateral;
        while self.done() < self.plan.vehicles && self.stopped().is_none() {
            let record = self.pass()?;
            let earlier_lift_off = lifted_off;
            lifted_off |= record.lift_off();
            // The first lift-off is reported as it happens; all of them are in the result.
            if record.lift_off() && !earlier_lift_off {
                let w = if record.flights > 0 {
                    format!(
                        "vehicle {}: the wheel lifts off and flies ({} flights, on the road {:.1} % of the lap, longest flight {:.3e} s; unilateral contact: the road receives nothing in flight; every such vehicle is listed in summary.json)",
                        record.vehicle,
                        record.flights,
                        100.0 * record.contact_fraction,
                        record.longest_flight
                    )
                } else if unilateral {
                    format!(
                        "vehicle {}: the total contact force falls to {:.6e} N < 0: the wheel would lift off, but this vehicle's flight is not modelled (the lumped half car stays glued; give its axles wheels, or name \"contact\": \"bilateral\" to say so) and the deformation law is outside its validity (every such vehicle is listed in summary.json)",
                        record.vehicle, record.min_contact_force
                    )
                } else {
                    format!(
                        "vehicle {}: the total contact force falls to {:.6e} N < 0: the wheel would lift off and the deformation law is outside its validity (every such vehicle is listed in summary.json)",
                        record.vehicle, record.min_contact_force
                    )
                };
                observer.warning(&w);
            }
            let vehicle = record.vehicle;
            if self.plan.stop.is_empty() && !warned_growth {
                let ratio = stop::amplitude_ratio(&self.state, vehicle);
                if ratio >= stop::GROWTH_WARNING_RATIO {
                    warned_growth = true;
                    observer.warning(&stop::growth_warning(vehicle, ratio));
                }
            }
            observer.passed(&self.state)?;
        }
        Ok(())
    }

    /// Runs the remaining vehicles and computes the typed result.
    pub fn finish(self, observer: &mut dyn Observer) -> Result<MultipassResult, Error> {
        self.finish_keeping(observer).map_err(|failed| failed.error)
    }

    /// [`Campaign::finish`], keeping what a failed run computed: on an error the result of the
    /// vehicles done before it (with [`MultipassResult::failure`] saying why and where it
    /// stopped), so that a failed run still has its tables and plots.
    pub fn finish_keeping(
        mut self,
        observer: &mut dyn Observer,
    ) -> Result<MultipassResult, Box<Failed>> {
        let ran = self.run(observer);
        let done = self.state.passes.len();
        let computed = result::compute(
            self.plan,
            self.state,
            self.initial_metrics,
            self.band_centres,
        );
        match (ran, computed) {
            (Ok(()), Ok(result)) => Ok(result),
            (Ok(()), Err(error)) => Err(Box::new(Failed {
                error,
                partial: None,
            })),
            (Err(error), computed) => {
                let partial = computed.ok().filter(|_| done > 0).map(|mut r| {
                    r.failure = Some(RunFailure {
                        reason: error.to_string(),
                        failed_vehicle: done + 1,
                        last_good_vehicle: done,
                    });
                    Box::new(r)
                });
                Err(Box::new(Failed { error, partial }))
            }
        }
    }
}
