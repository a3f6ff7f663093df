//! The drivers: what takes a vehicle to its periodic steady state on a rigid road and records
//! one lap's loads. One trait ([`SteadyLapDriver`]) for any vehicle model; [`Driver`] is the
//! enum over the shipped ones (a new model joins by implementing the trait and adding a variant).

use crate::config::PassageConfig;
use crate::error::PassageError;
pub use crate::exact::ExactDriver;
use crate::exact_wheeled::ExactWheeledDriver;
use crate::general::{GeneralLap, Run, general_lap};
use crate::lap::{Lap, WheelContact, load_statistics, window_means};
use crate::transient::{axle_entry, entry_height};
use crate::warm::WarmStart;
use crate::wheeled::{LumpedUnilateralDriver, WheeledHalfDriver, WheeledQuarterDriver};
use crate::work::PassageWork;
use nalgebra::{Vector2, Vector4};
use washboard_integrator::{Method, Start};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::hybrid::{HalfCarModel, QuarterCarModel, WheelMode};
use washboard_vehicle::{HalfCar, QuarterCar};

/// Anything that can drive a steady lap over a periodic road.
pub trait SteadyLapDriver {
    /// Drives the vehicle over `road` (the ring as the wheel sees it, a periodic spline with the
    /// configured spacing and samples) from `warm` (or from rest on the road when `None`) until
    /// the lap start repeats, then records one lap: the loads per sample and the statistics.
    fn steady_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
    ) -> Result<Lap, PassageError>;

    /// [`Self::steady_lap`] into `lap`, with `work` as reusable storage: the same lap, and on a
    /// driver that overrides it (the exact path) no allocation once `work` and `lap` have held
    /// one lap of this road. The default calls [`Self::steady_lap`] (allocating as it does).
    fn steady_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        let _ = work;
        *lap = self.steady_lap(config, road, warm)?;
        Ok(())
    }

    /// The transient passage into `lap` (see [`crate::transient`]): from the vehicle's entry
    /// state on `road`, `approach_laps` laps, then one lap recorded as [`Self::steady_lap_into`]
    /// records the periodic one (`laps` = `approach_laps + 1`, `residual` the recorded lap's
    /// own). Takes no warm start; `work` is scratch only. The default (a driver without one)
    /// is an error.
    fn transient_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        approach_laps: usize,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        let _ = (config, road, approach_laps, work, lap);
        Err(PassageError::InvalidConfig {
            name: "passage",
            value: f64::NAN,
            requirement: "this driver has no transient passage",
        })
    }

    /// The static load of each wheel [N] under gravity `g` [m/s²] (front first).
    fn static_loads(&self, gravity: f64) -> Vec<f64>;

    /// Checks that `warm` could start this driver (its kind, length and finiteness).
    fn accepts(&self, warm: &WarmStart) -> Result<(), String>;

    /// What drives the laps, in words.
    fn describe(&self, config: &PassageConfig) -> &'static str;

    /// Pieces per half knot interval of the exact path's event search (more than 1 where a half
    /// interval is long against the car's periods); `None` for the general integrator.
    fn exact_subintervals(&self) -> Option<usize> {
        None
    }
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

pub(crate) fn check_general(warm: &WarmStart, len: usize, wheels: usize) -> Result<(), String> {
    match warm {
        WarmStart::General { state, modes, .. } if state.len() == len && modes.len() == wheels => {
            if warm.is_finite() {
                Ok(())
            } else {
                Err("the state is not finite".into())
            }
        }
        WarmStart::General { state, modes, .. } => Err(format!(
            "holds {} state values and {} modes, this vehicle has {len} and {wheels}",
            state.len(),
            modes.len()
        )),
        WarmStart::Exact { .. } => {
            Err("belongs to the exact path, this run uses the general integrator".into())
        }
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

impl QuarterCarDriver {
    /// The lap `run` asks for (periodic from a warm start or rest, or transient from the entry).
    fn lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        run: Run<'_>,
    ) -> Result<Lap, PassageError> {
        check_road(config, road)?;
        let model = QuarterCarModel::new(self.car, road, config.speed)?;
        let start = match run {
            Run::Transient { .. } => Start::new(0.0, Vector2::new(entry_height(road), 0.0)),
            Run::Periodic(Some(w @ WarmStart::General { state, modes, .. })) => {
                self.accepts(w).map_err(PassageError::WarmStart)?;
                Start {
                    t: 0.0,
                    y: Vector2::new(state[0], state[1]),
                    mode: Some(modes[0]),
                    step: None,
                }
            }
            Run::Periodic(Some(w)) => {
                return Err(PassageError::WarmStart(self.accepts(w).unwrap_err()));
            }
            Run::Periodic(None) => Start::new(0.0, model.at_road(0.0)),
        };
        let w = config.half_width();
        let lap: GeneralLap<WheelMode, 2> =
            general_lap(&model, start, config, &[(-w, 0.0), (w, 0.0)], run)?;
        let ydot = |k: usize| -> Vec<f64> { lap.samples[k].iter().map(|y| y[1]).collect() };
        let lap_change = lap.solution.y[1] - lap.start.y[1];
        let loads = window_means(
            &lap.times[0],
            &ydot(0),
            &lap.times[1],
            &ydot(1),
            lap_change,
            2.0 * w / config.speed,
            -self.car.mass,
        );
        let static_load = self.car.mass * config.gravity;
        let (dlc, min_contact) = load_statistics(&[(&loads, static_load)]);
        Ok(Lap {
            contact: vec![WheelContact::ALWAYS],
            stats: lap.stats(dlc, min_contact),
            loads,
            warm: WarmStart::general(
                lap.next_state().iter().copied().collect(),
                vec![lap.solution.mode],
                Vec::new(),
            ),
        })
    }
}

impl SteadyLapDriver for QuarterCarDriver {
    fn steady_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
    ) -> Result<Lap, PassageError> {
        self.lap(config, road, Run::Periodic(warm))
    }

    fn transient_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        approach_laps: usize,
        _work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        *lap = self.lap(config, road, Run::Transient { approach_laps })?;
        Ok(())
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        vec![self.car.mass * gravity]
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), String> {
        check_general(warm, 2, 1)
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        general_words(config)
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

impl HalfCarDriver {
    /// The lap `run` asks for (periodic from a warm start or rest, or transient from the entry).
    fn lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        run: Run<'_>,
    ) -> Result<Lap, PassageError> {
        check_road(config, road)?;
        let car = &self.car;
        let model = HalfCarModel::new(*car, road, config.speed)?;
        let (sf, sr) = (car.front.distance, car.rear.distance);
        let start = match run {
            Run::Transient { .. } => {
                let [z, theta, _, _] = axle_entry(road, sf, sr);
                Start::new(0.0, Vector4::new(z, 0.0, theta, 0.0))
            }
            Run::Periodic(Some(w @ WarmStart::General { state, modes, .. })) => {
                self.accepts(w).map_err(PassageError::WarmStart)?;
                Start {
                    t: 0.0,
                    y: Vector4::new(state[0], state[1], state[2], state[3]),
                    mode: Some([modes[0], modes[1]]),
                    step: None,
                }
            }
            Run::Periodic(Some(w)) => {
                return Err(PassageError::WarmStart(self.accepts(w).unwrap_err()));
            }
            Run::Periodic(None) => Start::new(0.0, Vector4::zeros()),
        };
        let w = config.half_width();
        let windows = [(-w, sf), (w, sf), (-w, -sr), (w, -sr)];
        let lap: GeneralLap<[WheelMode; 2], 4> = general_lap(&model, start, config, &windows, run)?;
        let dt = 2.0 * w / config.speed;
        let wheelbase = sf + sr;
        let (m, j) = (car.mass, car.inertia);
        // The half-car force split: F_f = −(m s_r z̈ + J θ̈)/L and F_r = −(m s_f z̈ − J θ̈)/L, so
        // the window means come from Δż and Δθ̇.
        let momentum = |k: usize, a: f64, b: f64| -> Vec<f64> {
            lap.samples[k].iter().map(|y| a * y[1] + b * y[3]).collect()
        };
        let change = |a: f64, b: f64| {
            a * (lap.solution.y[1] - lap.start.y[1]) + b * (lap.solution.y[3] - lap.start.y[3])
        };
        let front = window_means(
            &lap.times[0],
            &momentum(0, m * sr, j),
            &lap.times[1],
            &momentum(1, m * sr, j),
            change(m * sr, j),
            dt,
            -1.0 / wheelbase,
        );
        let rear = window_means(
            &lap.times[2],
            &momentum(2, m * sf, -j),
            &lap.times[3],
            &momentum(3, m * sf, -j),
            change(m * sf, -j),
            dt,
            -1.0 / wheelbase,
        );
        let [s_f, s_r] = self.split(config.gravity);
        let (dlc, min_contact) = load_statistics(&[(&front, s_f), (&rear, s_r)]);
        let loads = front.iter().zip(&rear).map(|(a, b)| a + b).collect();
        Ok(Lap {
            contact: vec![WheelContact::ALWAYS; 2],
            stats: lap.stats(dlc, min_contact),
            loads,
            warm: WarmStart::general(
                lap.next_state().iter().copied().collect(),
                lap.solution.mode.to_vec(),
                Vec::new(),
            ),
        })
    }
}

impl SteadyLapDriver for HalfCarDriver {
    fn steady_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
    ) -> Result<Lap, PassageError> {
        self.lap(config, road, Run::Periodic(warm))
    }

    fn transient_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        approach_laps: usize,
        _work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        *lap = self.lap(config, road, Run::Transient { approach_laps })?;
        Ok(())
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        self.split(gravity).to_vec()
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), String> {
        check_general(warm, 4, 2)
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        general_words(config)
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
    fn steady_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
    ) -> Result<Lap, PassageError> {
        self.inner().steady_lap(config, road, warm)
    }

    fn steady_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        self.inner().steady_lap_into(config, road, warm, work, lap)
    }

    fn transient_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        approach_laps: usize,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        self.inner()
            .transient_lap_into(config, road, approach_laps, work, lap)
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        self.inner().static_loads(gravity)
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), String> {
        self.inner().accepts(warm)
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        self.inner().describe(config)
    }

    fn exact_subintervals(&self) -> Option<usize> {
        self.inner().exact_subintervals()
    }
}
