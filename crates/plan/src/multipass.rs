//! The multipass study's plan: the ring, the patch, the law, the passage, the linear vehicle and
//! the short-wave report, all resolved before the first vehicle.

use super::ring::initial_ring_with_warnings;
use super::traffic::FleetPlan;
use crate::pass_theory::PassTheory;
use crate::road_laws::RoadLaws;
pub use crate::short_wave::ShortWave;
use crate::short_wave::short_wave;
use crate::solver::{check_stiffness, integrator_options, steady_settings};
use crate::{TheoryError, invalid};
use washboard_error::Error;
use washboard_harmonic::linear::LinearVehicle;
use washboard_passage::{DriverChoice, LoadWindow, Passage, PassageConfig, PassageMode, Vehicle};
use washboard_road::{ContactPatch, DeformationLaw, Deposition, LoadBasis, RigidWheel, Ring};
use washboard_scenario::stop::StopSpec;
use washboard_scenario::{
    DeformationSpec, PassageChoice, Scenario, SolverMethod, SolverSpec, StudySpec, VehicleSpec,
};
use washboard_spectrum::{Analyser, Harmonic};
use washboard_vehicle::{Suspension, WheeledHalfCar, WheeledQuarterCar};

/// Everything a multipass campaign runs on.
#[derive(Debug, Clone)]
pub struct MultipassPlan {
    /// Vehicles K.
    pub vehicles: usize,
    /// Harmonics 1..=H tracked (FFT bins `j · ring_wavelengths`).
    pub harmonics: usize,
    /// Base wavelengths on the ring (harmonic j is FFT bin `j · ring_wavelengths`).
    pub ring_wavelengths: usize,
    /// The initial road.
    pub ring: Ring,
    /// Harmonics 1..=H of the initial road (row 0 of the cascade; its base amplitude, > 0,
    /// normalises the tables).
    pub initial: Vec<Harmonic>,
    /// The vehicle (for the analytic predictions).
    pub vehicle: VehicleSpec,
    /// Speed v [m/s].
    pub speed: f64,
    /// The deformation factor p [m/N] of a linear law (`None` for the power law).
    pub linear_p: Option<f64>,
    /// The contact patch through which the wheel sees the road.
    pub patch: ContactPatch,
    /// The deformation law.
    pub law: DeformationLaw,
    /// The law with its load basis, decay and pass scaling: what the campaign applies.
    pub deposition: Deposition,
    /// Represented passes per simulated passage M (`study.passes_per_vehicle`).
    pub passes_per_vehicle: usize,
    /// The pass-scaling error estimate for M > 1 (`None` for M = 1), or why there is none.
    pub scaling: Option<Result<super::scaling::ScalingError, TheoryError>>,
    /// The configured vehicle and its driver.
    pub passage: Passage,
    /// What each passage records: the periodic lap, the transient one, or the periodic one
    /// where it is found and else the transient one (`solver.passage`, `solver.approach_laps`).
    pub passage_mode: PassageMode,
    /// The linear part of the vehicle (ζ, R, c₃ dropped), or why there is none.
    pub linear: Result<LinearVehicle, TheoryError>,
    /// The short-wave report, or why it cannot be computed (then it is omitted with a warning;
    /// never a reason to discard results).
    pub short_wave: Result<ShortWave, TheoryError>,
    /// The identity a checkpoint must match (the run identity without `study.vehicles`).
    pub resume_identity: String,
    /// When the run ends before K vehicles.
    pub stop: StopSpec,
    /// Keep the road after every this many vehicles (`None`: no snapshots).
    pub snapshot_every: Option<usize>,
    /// Warnings about the initial road (a measured profile's seam), carried into the result.
    pub road_warnings: Vec<String>,
    /// Mixed traffic (`None`: every pass is `vehicle` at `speed` through `passage` and `patch`).
    pub fleet: Option<FleetPlan>,
    /// Relaxation, transport and hardening (none by default; [`crate::road_laws`]).
    pub laws: RoadLaws,
    /// The rigid wheel (`vehicle.contact_model: "rigid_wheel"`): the wheel follows the road's
    /// envelope and each load lands at its contact point (`None`: the patch).
    pub rigid_wheel: Option<RigidWheel>,
    /// The rigid wheel's shifted deposit per pass `E = p·ΣS·R_Δ` [m²] under the total load (0
    /// otherwise; [`crate::pass_theory::PassTheory::envelope_change`]).
    pub envelope: f64,
    /// The modes the cascade shows (`study.track`); `harmonics` is its span.
    pub track: crate::track::Track,
}

/// The passage configuration of a scenario.
pub fn passage_config(s: &Scenario) -> PassageConfig {
    PassageConfig {
        speed: s.speed,
        spacing: s.road.spacing(),
        samples: s.road.samples(),
        window: LoadWindow::from_contact_length(s.vehicle.contact_length()),
        gravity: s.gravity,
        contact: s.vehicle.contact(),
        options: integrator_options(&s.solver),
        steady: steady_settings(&s.solver),
    }
}

/// The linear part of the vehicle (ζ, R, c₃ dropped) for the analytic predictions.
pub fn linear_part(vehicle: &VehicleSpec) -> Result<LinearVehicle, TheoryError> {
    let lin = |s: &Suspension| Suspension::linear(s.stiffness, s.damping);
    let mut linear = *vehicle;
    match &mut linear {
        VehicleSpec::QuarterCar { car, .. } => {
            car.suspension = lin(&car.suspension);
        }
        VehicleSpec::HalfCar { car, .. } => {
            car.front.suspension = lin(&car.front.suspension);
            car.rear.suspension = lin(&car.rear.suspension);
        }
    }
    crate::linear::linear_vehicle(&linear).map_err(TheoryError::LinearResponse)
}

/// The passage's vehicle of a scenario (the two-mass models where it has wheels).
fn vehicle_of(vehicle: &VehicleSpec) -> Vehicle {
    match vehicle {
        VehicleSpec::QuarterCar {
            car,
            wheel: Some(wheel),
            ..
        } => Vehicle::WheeledQuarterCar(WheeledQuarterCar {
            body: *car,
            wheel: *wheel,
        }),
        VehicleSpec::HalfCar {
            car,
            wheels: Some([front_wheel, rear_wheel]),
            ..
        } => Vehicle::WheeledHalfCar(WheeledHalfCar {
            body: *car,
            front_wheel: *front_wheel,
            rear_wheel: *rear_wheel,
        }),
        VehicleSpec::QuarterCar { car, .. } => Vehicle::QuarterCar(*car),
        VehicleSpec::HalfCar { car, .. } => Vehicle::HalfCar(*car),
    }
}

/// Warnings about the vehicle's parameters: a tyre softer than the suspension it carries (a
/// valid but unusual car: the tyre, not the suspension, then sets the wheel-hop mode).
pub fn vehicle_warnings(vehicle: &VehicleSpec) -> Vec<String> {
    let mut out = Vec::new();
    let mut check = |path: &str, tyre: f64, suspension: f64| {
        if tyre < suspension {
            out.push(format!(
                "{path}.tyre.stiffness ({tyre} N/m) is softer than the suspension ({suspension} N/m): unusual for a road vehicle (tyres are typically 5-10 times stiffer)"
            ));
        }
    };
    match vehicle {
        VehicleSpec::QuarterCar {
            car,
            wheel: Some(w),
            ..
        } => check("vehicle.wheel", w.tyre.stiffness, car.suspension.stiffness),
        VehicleSpec::HalfCar {
            car,
            wheels: Some([f, r]),
            ..
        } => {
            check(
                "vehicle.front.wheel",
                f.tyre.stiffness,
                car.front.suspension.stiffness,
            );
            check(
                "vehicle.rear.wheel",
                r.tyre.stiffness,
                car.rear.suspension.stiffness,
            );
        }
        _ => {}
    }
    out
}

/// The passage kind a scenario's solver settings ask for.
pub fn passage_mode(solver: &SolverSpec) -> PassageMode {
    let approach_laps = solver.approach_laps;
    match solver.passage {
        PassageChoice::Periodic => PassageMode::Periodic,
        PassageChoice::Transient => PassageMode::Transient { approach_laps },
        PassageChoice::Auto => PassageMode::Auto { approach_laps },
    }
}

/// The passage's model of the scenario's vehicle (a half car needs inertia here).
pub(crate) fn passage_vehicle(s: &Scenario) -> Result<Vehicle, Error> {
    if let VehicleSpec::HalfCar { car, .. } = &s.vehicle {
        // The pitch equation J θ̈ = ... divides by J: a half car needs inertia here
        // (the linear studies allow μ = 0 as a limit).
        if car.inertia.is_nan() || car.inertia <= 0.0 {
            return Err(invalid(
                "vehicle.inertia",
                format!(
                    "must be > 0 for multipass (the pitch equation divides by it), got {}",
                    car.inertia
                ),
            ));
        }
    }
    let vehicle = vehicle_of(&s.vehicle);
    let loads = static_loads_of(&vehicle, s.gravity);
    if let Some(bad) = loads.iter().find(|l| l.is_nan() || **l <= 0.0) {
        return Err(invalid(
            "gravity",
            format!(
                "the vehicle never touches the road: its static wheel load is {bad} N under gravity {} m/s² (must be > 0)",
                s.gravity
            ),
        ));
    }
    Ok(vehicle)
}

/// Which driver the scenario's `solver.method` asks for.
pub(crate) fn driver_choice(s: &Scenario) -> DriverChoice {
    match s.solver.method {
        SolverMethod::Auto => DriverChoice::Auto,
        SolverMethod::Exact => DriverChoice::Exact,
        SolverMethod::Dopri5 | SolverMethod::Dop853 => DriverChoice::General,
    }
}

impl MultipassPlan {
    /// Resolves the multipass study of `s` (errors are bad input, naming the field).
    pub fn new(s: &Scenario) -> Result<Self, Error> {
        let StudySpec::Multipass {
            vehicles,
            harmonics,
            stop,
            snapshot_every,
            passes_per_vehicle,
            ..
        } = s.study
        else {
            return Err(invalid("study.type", "not a multipass study"));
        };
        let (ring, road_warnings) = initial_ring_with_warnings(s)?;
        let n = s.road.samples();
        let patch = ContactPatch::new(n, s.road.spacing(), s.vehicle.contact_length())
            .map_err(|e| invalid("vehicle.contact_length", e.to_string()))?;
        let law = match s.deformation {
            DeformationSpec::Linear { p } => DeformationLaw::Linear { p },
            DeformationSpec::Power { p, exponent } => DeformationLaw::Power { p, exponent },
        };
        law.validate()
            .map_err(|e| invalid("deformation", e.to_string()))?;
        let mut road_warnings = road_warnings;
        road_warnings.extend(vehicle_warnings(&s.vehicle));
        crate::scales::check(s, s.speed)?;
        let vehicle = passage_vehicle(s)?;
        let choice = driver_choice(s);
        let passage = Passage::new(&vehicle, passage_config(s), choice)
            .map_err(|e| invalid("vehicle", e.to_string()))?;
        check_stiffness(&passage, &s.solver).map_err(|e| invalid("vehicle", e))?;
        if passage.static_loads().iter().any(|l| !l.is_finite()) {
            return Err(invalid("gravity", "the static wheel loads are not finite"));
        }
        // Every wheel crosses every sample (the quarter car's one, both of the half car's), so
        // the total load of a sample is measured against the static loads of all of them.
        let deposition = Deposition {
            law,
            basis: s.deposition.load,
            static_load: passage.static_loads().iter().sum(),
            decay: s.deposition.decay,
            passes_per_step: passes_per_vehicle,
        };
        deposition.validate().map_err(|e| match s.deposition.load {
            LoadBasis::Total => invalid(
                "deformation.load",
                format!("{e} (the total load needs a positive static wheel load: check gravity)"),
            ),
            LoadBasis::Dynamic => invalid("deformation", e.to_string()),
        })?;
        let max_harmonics = n / (2 * s.road.ring_wavelengths);
        if harmonics == 0 || harmonics > max_harmonics {
            return Err(invalid(
                "study.harmonics",
                format!(
                    "must be in 1..={max_harmonics} (the ring resolves bins up to N/2), got {harmonics}"
                ),
            ));
        }
        let initial = Analyser::new(n, s.road.ring_wavelengths)
            .and_then(|mut a| a.analyse(ring.samples(), harmonics))
            .map_err(|e| invalid("road", e.to_string()))?
            .harmonics;
        if initial[0].amplitude.is_nan() || initial[0].amplitude <= 0.0 {
            return Err(invalid(
                "road.profile",
                "the initial road has no base harmonic to normalise by",
            ));
        }
        let laws = RoadLaws::new(&s.deposition.laws, s.deposition.load)?;
        let (rigid_wheel, envelope) =
            crate::rigid_wheel::rigid_wheel_of(s, deposition.static_load, passes_per_vehicle)?;
        let linear = linear_part(&s.vehicle);
        let scaling = (passes_per_vehicle > 1).then(|| {
            let theory = linear.as_ref().map_err(Clone::clone).map(|l| {
                PassTheory::single(
                    l,
                    s.speed,
                    s.vehicle.contact_length(),
                    s.deformation.p(),
                    s.road.spacing(),
                )
                .with_laws(&laws)
                .with_envelope(envelope)
            });
            super::scaling::estimate(s, theory.as_ref(), vehicles, passes_per_vehicle)
        });
        let short_wave = linear
            .as_ref()
            .map_err(Clone::clone)
            .and_then(|l| short_wave(s, l, &laws, envelope));
        Self {
            vehicles,
            harmonics,
            ring_wavelengths: s.road.ring_wavelengths,
            ring,
            initial,
            vehicle: s.vehicle,
            speed: s.speed,
            linear_p: match s.deformation {
                DeformationSpec::Linear { p } => Some(p),
                DeformationSpec::Power { .. } => None,
            },
            patch,
            law,
            deposition,
            passes_per_vehicle,
            scaling,
            passage,
            passage_mode: passage_mode(&s.solver),
            linear,
            short_wave,
            resume_identity: String::new(),
            stop,
            snapshot_every,
            road_warnings,
            fleet: None,
            laws,
            rigid_wheel,
            envelope,
            track: crate::track::Track::all(harmonics, None),
        }
        .with_traffic(s, vehicles)?
        .with_track(s)
    }

    /// The plan with its track resolved on the (fleet's) short-wave report: the campaign then
    /// tracks harmonics 1..=span, the initial row analysed to match.
    fn with_track(mut self, s: &Scenario) -> Result<Self, Error> {
        let track = crate::track::Track::resolve(s, self.short_wave.as_ref().ok(), &self.ring)?;
        if let Some(why) = &track.fallback {
            self.road_warnings.push(why.clone());
        }
        if track.span != self.harmonics {
            self.harmonics = track.span;
            self.initial = Analyser::new(self.ring.len(), self.ring_wavelengths)
                .and_then(|mut a| a.analyse(self.ring.samples(), track.span))
                .map_err(|e| invalid("road", e.to_string()))?
                .harmonics;
        }
        self.track = track;
        Ok(self)
    }

    /// The plan with the traffic of `s` (if any) planned; a mixed fleet's short-wave report and
    /// pass-scaling estimate are the fleet's ([`FleetPlan::theory`]).
    fn with_traffic(mut self, s: &Scenario, vehicles: usize) -> Result<Self, Error> {
        let Some(t) = &s.traffic else {
            return Ok(self);
        };
        let fleet = FleetPlan::new(s, t, vehicles)?;
        let laws = self.laws;
        let theory = fleet
            .theory(s.deformation.p(), s.road.spacing())
            .map(|t| t.with_diffusivity(laws.diffusivity));
        if !fleet.is_one_vehicle() {
            self.short_wave = theory
                .as_ref()
                .map_err(Clone::clone)
                .and_then(|t| ShortWave::of(t, s));
        }
        if self.passes_per_vehicle > 1 {
            // Every class's steps carry the error, each as often as its share: the fleet's
            // estimate (not the first class's alone).
            self.scaling = Some(super::scaling::estimate(
                s,
                theory.as_ref(),
                vehicles,
                self.passes_per_vehicle,
            ));
        }
        self.fleet = Some(fleet);
        Ok(self)
    }

    /// Warm-start slots: one per traffic class (each vehicle starts from the periodic state the
    /// previous vehicle of its own class left: the closest start there is, because another
    /// class's state belongs to another mass, another speed or even another driver), 1 without
    /// traffic.
    pub fn classes(&self) -> usize {
        self.fleet.as_ref().map_or(1, |f| f.classes.len())
    }

    /// The passage, the contact patch and the class (warm-start slot) of pass `pass`
    /// (1-based, at most [`Self::vehicles`]); a passage built for this pass (a speed
    /// distribution) lives in `slot`.
    pub fn vehicle_for<'a>(
        &'a self,
        pass: usize,
        slot: &'a mut Option<Passage>,
    ) -> Result<(&'a Passage, &'a ContactPatch, usize), Error> {
        let Some(fleet) = &self.fleet else {
            return Ok((&self.passage, &self.patch, 0));
        };
        let draw = fleet.sequence.get(pass - 1).ok_or_else(|| {
            Error::study_value(
                "traffic",
                format!("pass {pass} lies beyond the planned traffic sequence"),
            )
        })?;
        let class = &fleet.classes[draw.class];
        Ok((
            class.passage_at(draw.speed, slot)?,
            &class.patch,
            draw.class,
        ))
    }

    /// The deposition of a pass of class `class`: the plan's, measured against that class's
    /// static wheel loads (the total load basis reads them).
    pub fn deposition_for(&self, class: usize) -> Deposition {
        match &self.fleet {
            Some(fleet) => Deposition {
                static_load: fleet.classes[class].static_total,
                ..self.deposition
            },
            None => self.deposition,
        }
    }

    /// The road laws of a pass of class `class` (its own traction, if it has one).
    pub fn laws_for(&self, class: usize) -> &RoadLaws {
        self.fleet
            .as_ref()
            .map_or(&self.laws, |f| &f.classes[class].laws)
    }

    /// The rigid wheel of class `class`, if it has one.
    pub fn rigid_wheel_for(&self, class: usize) -> Option<&RigidWheel> {
        match &self.fleet {
            Some(f) => f.classes[class].rigid_wheel.as_ref(),
            None => self.rigid_wheel.as_ref(),
        }
    }

    /// True when some pass drives a rigid wheel.
    pub fn any_rigid_wheel(&self) -> bool {
        match &self.fleet {
            Some(f) => f.classes.iter().any(|c| c.rigid_wheel.is_some()),
            None => self.rigid_wheel.is_some(),
        }
    }

    /// True when some pass's road laws are spectral (relaxation or an active transport).
    pub fn any_spectral_laws(&self) -> bool {
        match &self.fleet {
            Some(f) => f.classes.iter().any(|c| c.laws.is_spectral()),
            None => self.laws.is_spectral(),
        }
    }

    /// The passage of class `class` at its fixed (or reference) speed: the warm-start check of
    /// a checkpoint.
    pub fn class_passage(&self, class: usize) -> &Passage {
        self.fleet
            .as_ref()
            .map_or(&self.passage, |f| &f.classes[class].passage)
    }
}

/// Static wheel loads [N] of `vehicle` under `gravity` (front first), before any driver is
/// built: the weight for the quarter cars, the lever rule (plus each wheel's own weight) for
/// the half cars.
fn static_loads_of(vehicle: &Vehicle, gravity: f64) -> Vec<f64> {
    let split = |car: &washboard_vehicle::HalfCar| {
        let l = car.front.distance + car.rear.distance;
        [
            car.mass * gravity * car.rear.distance / l,
            car.mass * gravity * car.front.distance / l,
        ]
    };
    match vehicle {
        Vehicle::QuarterCar(c) => vec![c.mass * gravity],
        Vehicle::WheeledQuarterCar(c) => vec![c.total_mass() * gravity],
        Vehicle::HalfCar(c) => split(c).to_vec(),
        Vehicle::WheeledHalfCar(c) => {
            washboard_vehicle::hybrid::wheeled_half_static_loads(c, gravity).to_vec()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::MultipassPlan;
    use serde_json::json;
    use washboard_scenario::from_value;

    fn scenario(gravity: f64, tyre: f64) -> washboard_scenario::Scenario {
        // `gravity` as the file gives it (the parser refuses ≤ 0)
        from_value(
            json!({
                "vehicle": { "type": "quarter_car", "mass": 400.0,
                    "suspension": { "stiffness": 2.0e4, "damping": 1.5e3 },
                    "wheel": { "mass": 40.0, "tyre": { "stiffness": tyre } } },
                "road": { "profile": { "type": "harmonic", "wavelength": 2.0, "amplitude": 0.003 },
                          "ring_wavelengths": 4, "samples_per_wavelength": 64 },
                "speed": 15.0,
                "gravity": gravity,
                "deformation": { "law": "linear", "p": 1e-6 },
                "study": { "type": "multipass", "vehicles": 2, "harmonics": 4 }
            }),
            "x",
        )
        .unwrap()
    }

    #[test]
    fn a_vehicle_that_never_touches_the_road_is_bad_input() {
        // the scenario refuses gravity ≤ 0 itself (`gravity: must be > 0`); the plan's own check
        // (static loads > 0) guards a scenario built in code
        let mut s = scenario(9.81, 2.0e5);
        assert!(MultipassPlan::new(&s).is_ok());
        for g in [0.0, -9.81] {
            s.gravity = g;
            let Err(washboard_error::Error::Invalid(e)) = MultipassPlan::new(&s) else {
                panic!("gravity {g} accepted");
            };
            assert_eq!(e.path, "gravity");
            assert!(
                e.message.contains("never touches the road"),
                "{}",
                e.message
            );
        }
    }

    #[test]
    fn a_tyre_softer_than_its_suspension_is_warned_about() {
        let soft = MultipassPlan::new(&scenario(9.81, 1.0e4)).unwrap();
        assert!(
            soft.road_warnings
                .iter()
                .any(|w| w.starts_with("vehicle.wheel.tyre.stiffness")),
            "{:?}",
            soft.road_warnings
        );
        let usual = MultipassPlan::new(&scenario(9.81, 2.0e5)).unwrap();
        assert!(usual.road_warnings.is_empty());
    }
}
