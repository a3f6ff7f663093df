//! # washboard-passage
//!
//! One vehicle's passage over a periodic road ring, in one place: drive the vehicle on the
//! (rigid, as the wheel sees it) road until the state at the lap start repeats, then record one
//! lap and turn it into the load each road sample receives ([`Lap`]).
//!
//! - [`PassageConfig`]: speed [m/s], sample spacing [m] and count, load window, gravity,
//!   integrator options and steady-state settings;
//! - [`Passage`]: a configured vehicle; [`Passage::steady_lap`]`(road, warm) -> Lap` for every
//!   vehicle and driver;
//! - [`SteadyLapDriver`]: the one trait a vehicle model implements to join (the shipped
//!   [`ExactDriver`], [`QuarterCarDriver`] and [`HalfCarDriver`], dispatched by [`Driver`]);
//! - [`Lap`], [`LapStats`]: the loads and the statistics, each defined once (see [`lap`]: the
//!   dynamic load coefficient is the spread of the window-mean loads on every path);
//! - [`WarmStart`], [`ContactMode`]: the serialisable state handed to the next vehicle;
//! - [`PassageWork`]: the buffers [`Passage::steady_lap_into`] reuses from lap to lap;
//! - [`transient`]: the transient passage ([`Passage::transient_lap_into`]: from a defined
//!   entry state, `approach_laps` laps, then one lap recorded) for vehicles without a periodic
//!   lap, and [`Passage::lap_into`] choosing by [`PassageMode`] (`periodic`, `transient`,
//!   `auto`: the periodic lap, else the transient one), with what each kind of passage models
//!   and when to choose which;
//! - [`residuals`]: what the residuals of a failed steady-state search did (falling at a rate,
//!   growing, oscillating, no trend), which the error message says.

mod config;
mod driver;
mod error;
mod exact;
mod exact_wheeled;
mod general;
pub mod lap;
pub mod residuals;
pub mod transient;
mod unilateral;
mod warm;
mod wheeled;
mod work;

pub use config::{LoadWindow, PassageConfig};
pub use driver::{Driver, ExactDriver, HalfCarDriver, QuarterCarDriver, SteadyLapDriver};
pub use error::{PassageError, WarmStartMismatch};
pub use exact_wheeled::ExactWheeledDriver;
pub use lap::{Lap, LapRequest, LapRun, LapStats, WheelContact};
pub use residuals::{ResidualTrend, classify_residuals};
pub use transient::{DEFAULT_APPROACH_LAPS, PassageKind, PassageMode, PassageOutcome};
pub use unilateral::LumpedUnilateralDriver;
pub use warm::{ContactMode, WarmStart};
pub use wheeled::{WheeledHalfDriver, WheeledQuarterDriver};
pub use work::PassageWork;

use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::{ContactLaw, HalfCar, QuarterCar, WheeledHalfCar, WheeledQuarterCar};

/// A vehicle model a passage can drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Vehicle {
    /// The quarter car (one mass on one suspension element).
    QuarterCar(QuarterCar),
    /// The pitch-plane half car.
    HalfCar(HalfCar),
    /// The two-mass quarter car: body, suspension, wheel and tyre.
    WheeledQuarterCar(WheeledQuarterCar),
    /// The half car with a wheel and tyre on each axle.
    WheeledHalfCar(WheeledHalfCar),
}

/// Which integration drives the laps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriverChoice {
    /// The exact path where it applies (piecewise-linear quarter car), else the general one.
    Auto,
    /// The exact path; an error where it does not apply.
    Exact,
    /// The event-aware integrator of [`PassageConfig::options`].
    General,
}

/// A configured vehicle: its driver and the passage configuration.
#[derive(Debug, Clone)]
pub struct Passage {
    config: PassageConfig,
    driver: Driver,
}

impl Passage {
    /// Chooses and builds the driver for `vehicle` (checks the configuration and the vehicle).
    ///
    /// Lumped cars under [`ContactLaw::Bilateral`] get today's drivers (the exact path for the
    /// piecewise-linear quarter car). The lumped quarter car under [`ContactLaw::Unilateral`]
    /// gets the same driver wrapped in a [`LumpedUnilateralDriver`], which re-drives a lap with
    /// lift-off on the general path with the flight mode. The lumped half car under unilateral
    /// contact keeps the glued driver (its flight mode is not modelled: a lap with lift-off stays
    /// glued and the campaign says so; give its axles wheels for flights). The two-mass quarter
    /// car with a piecewise-linear suspension gets the exact path ([`ExactWheeledDriver`], both
    /// contact laws) unless the general one is asked for; the other wheeled cars get the general
    /// drivers.
    pub fn new(
        vehicle: &Vehicle,
        config: PassageConfig,
        choice: DriverChoice,
    ) -> Result<Self, PassageError> {
        config.validate()?;
        let glued = match vehicle {
            Vehicle::WheeledQuarterCar(car) => {
                let exact = match choice {
                    DriverChoice::Auto => car.body.suspension.cubic_stiffness == 0.0,
                    DriverChoice::Exact => true,
                    DriverChoice::General => false,
                };
                let driver = if exact {
                    // A cubic spring under `Exact`: the exact path's own error says why.
                    Driver::ExactWheeled(Box::new(ExactWheeledDriver::new(car, &config)?))
                } else {
                    Driver::WheeledQuarterCar(WheeledQuarterDriver::new(car, &config)?)
                };
                return Ok(Self { driver, config });
            }
            Vehicle::WheeledHalfCar(car) => {
                if choice == DriverChoice::Exact {
                    return Err(exact_refused());
                }
                return Ok(Self {
                    driver: Driver::WheeledHalfCar(WheeledHalfDriver::new(car, &config)?),
                    config,
                });
            }
            Vehicle::QuarterCar(_) | Vehicle::HalfCar(_) => Self::glued(vehicle, &config, choice)?,
        };
        let driver = match (vehicle, config.contact) {
            (Vehicle::QuarterCar(car), ContactLaw::Unilateral) => {
                Driver::LumpedUnilateral(LumpedUnilateralDriver::new(car, glued, &config)?)
            }
            (Vehicle::HalfCar(_), ContactLaw::Unilateral) => {
                if self::lumped_static_load_positive(&glued, config.gravity) {
                    glued
                } else {
                    return Err(PassageError::InvalidConfig {
                        name: "gravity",
                        value: config.gravity,
                        requirement: "the static wheel loads must be positive (the vehicle must touch the road)",
                    });
                }
            }
            _ => glued,
        };
        Ok(Self { config, driver })
    }

    /// Today's driver of a lumped car (the glued contact).
    fn glued(
        vehicle: &Vehicle,
        config: &PassageConfig,
        choice: DriverChoice,
    ) -> Result<Driver, PassageError> {
        let config = *config;
        Ok(match (vehicle, choice) {
            (Vehicle::QuarterCar(car), DriverChoice::Auto | DriverChoice::Exact)
                if car.suspension.cubic_stiffness == 0.0 =>
            {
                Driver::Exact(Box::new(ExactDriver::new(car, &config)?))
            }
            (Vehicle::QuarterCar(car), DriverChoice::Exact) => {
                // The exact path's own error (cubic stiffness) says why.
                Driver::Exact(Box::new(ExactDriver::new(car, &config)?))
            }
            (Vehicle::HalfCar(_), DriverChoice::Exact) => {
                return Err(exact_refused());
            }
            (Vehicle::QuarterCar(car), _) => {
                Driver::QuarterCar(QuarterCarDriver::new(car, &config)?)
            }
            (Vehicle::HalfCar(car), _) => Driver::HalfCar(HalfCarDriver::new(car, &config)?),
            (Vehicle::WheeledQuarterCar(_) | Vehicle::WheeledHalfCar(_), _) => {
                return Err(exact_refused());
            }
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PassageConfig {
        &self.config
    }

    /// The driver.
    pub fn driver(&self) -> &Driver {
        &self.driver
    }

    /// One steady lap over `road` (a periodic spline with the configured samples and spacing)
    /// from `warm` (from rest when `None`).
    pub fn steady_lap(
        &self,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
    ) -> Result<Lap, PassageError> {
        self.driver.steady_lap(&self.config, road, warm)
    }

    /// [`Self::steady_lap`] into `lap`, reusing `work` and `lap`'s storage (see
    /// [`SteadyLapDriver::steady_lap_into`]: no allocation on the exact path once both have held
    /// one lap of this road).
    pub fn steady_lap_into(
        &self,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        self.driver
            .steady_lap_into(&self.config, road, warm, work, lap)
    }

    /// Checks that `warm` could start this passage's driver.
    pub fn accepts(&self, warm: &WarmStart) -> Result<(), WarmStartMismatch> {
        self.driver.accepts(warm)
    }

    /// Static wheel loads [N] (front first).
    pub fn static_loads(&self) -> Vec<f64> {
        self.driver.static_loads(self.config.gravity)
    }

    /// What drives the laps, in words.
    pub fn describe(&self) -> &'static str {
        self.driver.describe(&self.config)
    }

    /// Refuses, before any lap, a vehicle whose periodic search the general integrator would
    /// refuse as stiff at its first lap ([`SteadyLapDriver::check_stiffness`]); `Ok` on the
    /// exact path.
    pub fn check_stiffness(&self) -> Result<(), PassageError> {
        self.driver.check_stiffness(&self.config)
    }

    /// Pieces per half knot interval of the exact path's event search; `None` on the general
    /// integrator.
    pub fn exact_subintervals(&self) -> Option<usize> {
        self.driver.exact_subintervals()
    }
}

/// The exact path's refusal of a vehicle it does not cover.
fn exact_refused() -> PassageError {
    PassageError::InvalidConfig {
        name: "driver",
        value: f64::NAN,
        requirement: "the exact path needs a piecewise-linear quarter car",
    }
}

/// True when every static wheel load of `driver` is positive under `gravity`.
fn lumped_static_load_positive(driver: &Driver, gravity: f64) -> bool {
    driver.static_loads(gravity).iter().all(|&l| l > 0.0)
}
