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
//! - [`WarmStart`], [`ContactMode`]: the serialisable state handed to the next vehicle.

mod config;
mod driver;
mod error;
mod exact_wheeled;
mod general;
pub mod lap;
mod warm;

pub use config::{LoadWindow, PassageConfig};
pub use driver::{Driver, ExactDriver, HalfCarDriver, QuarterCarDriver, SteadyLapDriver};
pub use error::PassageError;
pub use exact_wheeled::ExactWheeledDriver;
pub use lap::{Lap, LapStats, WheelContact};
pub use warm::{ContactMode, WarmStart};

use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::{HalfCar, QuarterCar, WheeledQuarterCar};

/// A vehicle model a passage can drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Vehicle {
    /// The quarter car (one mass on one suspension element).
    QuarterCar(QuarterCar),
    /// The pitch-plane half car.
    HalfCar(HalfCar),
    /// The two-mass quarter car: body, suspension, wheel and tyre.
    WheeledQuarterCar(WheeledQuarterCar),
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
    pub fn new(
        vehicle: &Vehicle,
        config: PassageConfig,
        choice: DriverChoice,
    ) -> Result<Self, PassageError> {
        config.validate()?;
        let driver = match (vehicle, choice) {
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
                return Err(PassageError::InvalidConfig {
                    name: "driver",
                    value: f64::NAN,
                    requirement: "the exact path needs a piecewise-linear quarter car",
                });
            }
            (Vehicle::QuarterCar(car), _) => {
                Driver::QuarterCar(QuarterCarDriver::new(car, &config)?)
            }
            (Vehicle::HalfCar(car), _) => Driver::HalfCar(HalfCarDriver::new(car, &config)?),
            (Vehicle::WheeledQuarterCar(car), DriverChoice::Auto | DriverChoice::Exact) => {
                // A cubic spring: the exact path's own error says why.
                Driver::ExactWheeled(Box::new(ExactWheeledDriver::new(car, &config)?))
            }
            (Vehicle::WheeledQuarterCar(_), DriverChoice::General) => {
                return Err(PassageError::InvalidConfig {
                    name: "driver",
                    value: f64::NAN,
                    requirement: "the general path of the two-mass quarter car is not available in this build; use the exact path (piecewise-linear suspension)",
                });
            }
        };
        Ok(Self { config, driver })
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

    /// Checks that `warm` could start this passage's driver.
    pub fn accepts(&self, warm: &WarmStart) -> Result<(), String> {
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

    /// Pieces per half knot interval of the exact path's event search; `None` on the general
    /// integrator.
    pub fn exact_subintervals(&self) -> Option<usize> {
        self.driver.exact_subintervals()
    }
}
