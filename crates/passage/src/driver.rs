//! The drivers: what takes a vehicle to its periodic steady state on a rigid road and records
//! one lap's loads. One trait ([`SteadyLapDriver`]) for any vehicle model; [`Driver`] is the
//! enum over the shipped ones (a new model joins by implementing the trait and adding a variant).

use crate::config::PassageConfig;
use crate::error::{PassageError, WarmStartMismatch};
pub use crate::exact::ExactDriver;
use crate::exact_wheeled::ExactWheeledDriver;
use crate::general::{GeneralLap, general_lap};
use crate::lap::{Lap, LapRequest, LapRun, WheelContact, load_statistics};
use crate::transient::{axle_entry, entry_height};
use crate::unilateral::LumpedUnilateralDriver;
use crate::warm::WarmStart;
use crate::wheeled::{WheeledHalfDriver, WheeledQuarterDriver};
use crate::work::PassageWork;
use nalgebra::{Vector2, Vector4};
use washboard_integrator::{Method, Start};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::hybrid::{HalfCarModel, QuarterCarModel, WheelMode};
use washboard_vehicle::{HalfCar, QuarterCar};

/// Anything that can drive a steady lap over a periodic road. A driver writes one lap method,
/// [`Self::lap_into`]; the periodic and transient laps, in place or allocated, are its defaults.
pub trait SteadyLapDriver {
    /// The lap `request.run` asks for into `lap` (every field overwritten), with
    /// `request.work` as reusable storage: [`LapRun::Periodic`] drives the vehicle over `road` (the ring as the wheel sees
    /// it, a periodic spline with the configured spacing and samples) from the warm start (or
    /// from rest on the road when `None`) until the lap start repeats, then records one lap (the
    /// loads per sample and the statistics); [`LapRun::Transient`] is the transient passage
    /// (see [`crate::transient`]): from the vehicle's entry state, `approach_laps` laps, then
    /// one lap recorded the same way (`laps` = `approach_laps + 1`, `residual` the recorded
    /// lap's own; no warm start, `work` scratch only). A driver without a transient passage
    /// answers that run with an error. The road's sample count is checked by the callers
    /// ([`Self::steady_lap_into`], [`Self::transient_lap_into`]). On a driver that reuses `work` and `lap` (the exact
    /// path) no allocation once both have held one lap of this road.
    fn lap_into(&self, request: LapRequest<'_>, lap: &mut Lap) -> Result<(), PassageError>;

    /// The periodic lap ([`Self::steady_lap_into`]) in a new lap and workspace.
    fn steady_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
    ) -> Result<Lap, PassageError> {
        let mut lap = Lap::empty();
        self.steady_lap_into(config, road, warm, &mut PassageWork::new(), &mut lap)?;
        Ok(lap)
    }

    /// The periodic lap from `warm` into `lap` ([`Self::lap_into`] with [`LapRun::Periodic`],
    /// after checking that `road` has the configured samples).
    fn steady_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        check_road(config, road)?;
        let run = LapRun::Periodic(warm);
        self.lap_into(LapRequest::new(config, road, run, work), lap)
    }

    /// The transient passage after `approach_laps` laps into `lap` ([`Self::lap_into`] with
    /// [`LapRun::Transient`], after checking that `road` has the configured samples).
    fn transient_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        approach_laps: usize,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        check_road(config, road)?;
        let run = LapRun::Transient { approach_laps };
        self.lap_into(LapRequest::new(config, road, run, work), lap)
    }

    /// The static load of each wheel [N] under gravity `g` [m/s²] (front first).
    fn static_loads(&self, gravity: f64) -> Vec<f64>;

    /// Checks that `warm` could start this driver (its kind, length and finiteness).
    fn accepts(&self, warm: &WarmStart) -> Result<(), WarmStartMismatch>;

    /// What drives the laps, in words.
    fn describe(&self, config: &PassageConfig) -> &'static str;

    /// Pieces per half knot interval of the exact path's event search (more than 1 where a half
    /// interval is long against the car's periods); `None` for the general integrator.
    fn exact_subintervals(&self) -> Option<usize> {
        None
    }

    /// The stiffness test the periodic search of a driver on the general integrator makes
    /// before its first lap ([`washboard_vehicle::hybrid::check_stiffness`] on the lap
    /// `N Δx / v`), made without a road: it reads the car, the speed, the ring's length and the
    /// method only, so a plan can refuse what the first vehicle's search would. `Ok` for the
    /// exact path (no step-size limit) and by default.
    fn check_stiffness(&self, config: &PassageConfig) -> Result<(), PassageError> {
        let _ = config;
        Ok(())
    }
}

/// [`washboard_vehicle::hybrid::check_stiffness`] of `model` over one lap of `config`.
pub(crate) fn stiffness_of<S, const N: usize>(
    model: &S,
    config: &PassageConfig,
) -> Result<(), PassageError>
where
    S: washboard_integrator::PiecewiseSmooth<N>,
{
    washboard_vehicle::hybrid::check_stiffness(model, config.period(), &config.options)?;
    Ok(())
}

pub(crate) fn general_words(config: &PassageConfig) -> &'static str {
    match config.options.method {
        Method::Dop853 => "event-aware DOP853 with dense output",
        _ => "event-aware DOPRI5 with dense output",
    }
}

/// A flat ring standing in for the road while a driver checks its model's parameters: the
/// models' constructors read the car, speed and gravity, never the road, and the configured
/// sampling is checked by [`PassageConfig::validate`]. The fewest samples, so that a passage
/// built per pass (a traffic class at a drawn speed) costs no spline solve of the ring's size.
pub(crate) fn check_ring(config: &PassageConfig) -> Result<PeriodicCubicSpline, PassageError> {
    Ok(PeriodicCubicSpline::new(
        &[0.0; PeriodicCubicSpline::MIN_SAMPLES],
        config.spacing,
    )?)
}

pub(crate) fn check_road(
    config: &PassageConfig,
    road: &PeriodicCubicSpline,
) -> Result<(), PassageError> {
    if road.len() != config.samples {
        return Err(PassageError::RoadMismatch {
            expected: config.samples,
            found: road.len(),
        });
    }
    Ok(())
}

pub(crate) fn check_general(
    warm: &WarmStart,
    len: usize,
    wheels: usize,
) -> Result<(), WarmStartMismatch> {
    match warm {
        WarmStart::General { state, modes, .. } if state.len() == len && modes.len() == wheels => {
            if warm.is_finite() {
                Ok(())
            } else {
                Err(WarmStartMismatch::NotFinite)
            }
        }
        WarmStart::General { state, modes, .. } => Err(WarmStartMismatch::Shape {
            state: state.len(),
            modes: modes.len(),
            len,
            wheels,
        }),
        WarmStart::Exact { .. } => Err(WarmStartMismatch::ExactPath),
    }
}

/// The event-aware adaptive integrator on any quarter car.
#[derive(Debug, Clone, Copy)]
pub struct QuarterCarDriver {
    car: QuarterCar,
}

impl QuarterCarDriver {
    /// The driver; checks the car (on a flat stand-in road).
    pub fn new(car: &QuarterCar, config: &PassageConfig) -> Result<Self, PassageError> {
        config.validate()?;
        let flat = check_ring(config)?;
        QuarterCarModel::new(*car, &flat, config.speed)?;
        Ok(Self { car: *car })
    }
}

impl SteadyLapDriver for QuarterCarDriver {
    /// The lap `run` asks for (periodic from a warm start or rest, or transient from the entry).
    fn lap_into(&self, request: LapRequest<'_>, out: &mut Lap) -> Result<(), PassageError> {
        let (config, road, run) = (request.config, request.road, request.run);
        let model = QuarterCarModel::new(self.car, road, config.speed)?;
        let start = match run {
            LapRun::Transient { .. } => Start::new(0.0, Vector2::new(entry_height(road), 0.0)),
            LapRun::Periodic(Some(w @ WarmStart::General { state, modes, .. })) => {
                self.accepts(w).map_err(PassageError::WarmStart)?;
                Start {
                    t: 0.0,
                    y: Vector2::new(state[0], state[1]),
                    mode: Some(modes[0]),
                    step: None,
                }
            }
            LapRun::Periodic(Some(w)) => {
                return Err(PassageError::WarmStart(self.accepts(w).unwrap_err()));
            }
            LapRun::Periodic(None) => Start::new(0.0, model.at_road(0.0)),
        };
        let w = config.half_width();
        let lap: GeneralLap<WheelMode, 2> =
            general_lap(&model, start, config, &[(-w, 0.0), (w, 0.0)], run)?;
        let lap_change = lap.solution.y[1] - lap.start.y[1];
        let loads = lap.window_means(0, config, |y| y[1], lap_change, -self.car.mass);
        let static_load = self.car.mass * config.gravity;
        let (dlc, min_contact) = load_statistics(&[(&loads, static_load)]);
        *out = Lap {
            contact: vec![WheelContact::ALWAYS],
            stats: lap.stats(dlc, min_contact),
            loads,
            warm: WarmStart::general(
                lap.next_state().iter().copied().collect(),
                vec![lap.solution.mode],
                Vec::new(),
            ),
        };
        Ok(())
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        vec![self.car.mass * gravity]
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), WarmStartMismatch> {
        check_general(warm, 2, 1)
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        general_words(config)
    }
    fn check_stiffness(&self, config: &PassageConfig) -> Result<(), PassageError> {
        stiffness_of(
            &QuarterCarModel::new(self.car, &check_ring(config)?, config.speed)?,
            config,
        )
    }
}

/// The event-aware adaptive integrator on the half car (both wheels on the same ring).
#[derive(Debug, Clone, Copy)]
pub struct HalfCarDriver {
    car: HalfCar,
}

impl HalfCarDriver {
    /// The driver; checks the car on a flat stand-in road (the inertia must
    /// be positive here: the pitch equation divides by it).
    pub fn new(car: &HalfCar, config: &PassageConfig) -> Result<Self, PassageError> {
        config.validate()?;
        let flat = check_ring(config)?;
        HalfCarModel::new(*car, &flat, config.speed)?;
        Ok(Self { car: *car })
    }

    /// Static loads `[S_f, S_r]` [N]: the weight split by the lever rule.
    fn split(&self, gravity: f64) -> [f64; 2] {
        let car = &self.car;
        let wheelbase = car.front.distance + car.rear.distance;
        let weight = car.mass * gravity;
        [
            weight * car.rear.distance / wheelbase,
            weight * car.front.distance / wheelbase,
        ]
    }
}

impl SteadyLapDriver for HalfCarDriver {
    /// The lap `run` asks for (periodic from a warm start or rest, or transient from the entry).
    fn lap_into(&self, request: LapRequest<'_>, out: &mut Lap) -> Result<(), PassageError> {
        let (config, road, run) = (request.config, request.road, request.run);
        let car = &self.car;
        let model = HalfCarModel::new(*car, road, config.speed)?;
        let (sf, sr) = (car.front.distance, car.rear.distance);
        let start = match run {
            LapRun::Transient { .. } => {
                let [z, theta, _, _] = axle_entry(road, sf, sr);
                Start::new(0.0, Vector4::new(z, 0.0, theta, 0.0))
            }
            LapRun::Periodic(Some(w @ WarmStart::General { state, modes, .. })) => {
                self.accepts(w).map_err(PassageError::WarmStart)?;
                Start {
                    t: 0.0,
                    y: Vector4::new(state[0], state[1], state[2], state[3]),
                    mode: Some([modes[0], modes[1]]),
                    step: None,
                }
            }
            LapRun::Periodic(Some(w)) => {
                return Err(PassageError::WarmStart(self.accepts(w).unwrap_err()));
            }
            LapRun::Periodic(None) => Start::new(0.0, Vector4::zeros()),
        };
        let w = config.half_width();
        let windows = [(-w, sf), (w, sf), (-w, -sr), (w, -sr)];
        let lap: GeneralLap<[WheelMode; 2], 4> = general_lap(&model, start, config, &windows, run)?;
        let wheelbase = sf + sr;
        let (m, j) = (car.mass, car.inertia);
        // The half-car force split: F_f = −(m s_r z̈ + J θ̈)/L and F_r = −(m s_f z̈ − J θ̈)/L, so
        // the window means come from Δż and Δθ̇.
        let means = |k: usize, a: f64, b: f64| {
            let change =
                a * (lap.solution.y[1] - lap.start.y[1]) + b * (lap.solution.y[3] - lap.start.y[3]);
            let q = |y: &Vector4<f64>| a * y[1] + b * y[3];
            lap.window_means(k, config, q, change, -1.0 / wheelbase)
        };
        let front = means(0, m * sr, j);
        let rear = means(2, m * sf, -j);
        let [s_f, s_r] = self.split(config.gravity);
        let (dlc, min_contact) = load_statistics(&[(&front, s_f), (&rear, s_r)]);
        let loads = front.iter().zip(&rear).map(|(a, b)| a + b).collect();
        *out = Lap {
            contact: vec![WheelContact::ALWAYS; 2],
            stats: lap.stats(dlc, min_contact),
            loads,
            warm: WarmStart::general(
                lap.next_state().iter().copied().collect(),
                lap.solution.mode.to_vec(),
                Vec::new(),
            ),
        };
        Ok(())
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        self.split(gravity).to_vec()
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), WarmStartMismatch> {
        check_general(warm, 4, 2)
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        general_words(config)
    }
    fn check_stiffness(&self, config: &PassageConfig) -> Result<(), PassageError> {
        stiffness_of(
            &HalfCarModel::new(self.car, &check_ring(config)?, config.speed)?,
            config,
        )
    }
}

/// The shipped drivers.
// One driver per plan, built once: the size of the largest variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Driver {
    /// Exact propagation (piecewise-linear quarter car).
    Exact(Box<ExactDriver>),
    /// Event-aware integrator, quarter car.
    QuarterCar(QuarterCarDriver),
    /// Event-aware integrator, half car.
    HalfCar(HalfCarDriver),
    /// Event-aware integrator, two-mass quarter car (body, wheel, tyre).
    WheeledQuarterCar(WheeledQuarterDriver),
    /// Event-aware integrator, half car with wheels and tyres.
    WheeledHalfCar(WheeledHalfDriver),
    /// The lumped quarter car under unilateral contact (glued driver, flight re-drive).
    LumpedUnilateral(LumpedUnilateralDriver),
    /// Exact propagation (piecewise-linear two-mass quarter car).
    ExactWheeled(Box<ExactWheeledDriver>),
}

impl Driver {
    fn inner(&self) -> &dyn SteadyLapDriver {
        match self {
            Driver::Exact(d) => d.as_ref(),
            Driver::QuarterCar(d) => d,
            Driver::HalfCar(d) => d,
            Driver::WheeledQuarterCar(d) => d,
            Driver::WheeledHalfCar(d) => d,
            Driver::LumpedUnilateral(d) => d,
            Driver::ExactWheeled(d) => d.as_ref(),
        }
    }
}

impl SteadyLapDriver for Driver {
    fn lap_into(&self, request: LapRequest<'_>, lap: &mut Lap) -> Result<(), PassageError> {
        self.inner().lap_into(request, lap)
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        self.inner().static_loads(gravity)
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), WarmStartMismatch> {
        self.inner().accepts(warm)
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        self.inner().describe(config)
    }

    fn exact_subintervals(&self) -> Option<usize> {
        self.inner().exact_subintervals()
    }
    fn check_stiffness(&self, config: &PassageConfig) -> Result<(), PassageError> {
        self.inner().check_stiffness(config)
    }
}
