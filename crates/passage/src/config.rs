//! What a passage needs to know besides the vehicle: speed, road sampling, the load window, the
//! integrator and the steady-state search.

use crate::error::PassageError;
use washboard_integrator::Options;
use washboard_vehicle::ContactLaw;
use washboard_vehicle::hybrid::SteadySettings;

/// How the wheel force is turned into the load one road sample receives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoadWindow {
    /// Point contact (the paper's): sample i receives the mean wheel force while the wheel
    /// crosses the cell `[x_i − Δx/2, x_i + Δx/2]`.
    Cell,
    /// A tyre contact patch of this length a [m] (> 0) spreading the force uniformly: sample i
    /// receives the mean wheel force while the patch `[x_i − a/2, x_i + a/2]` covers it (exact, no
    /// Δx in it).
    Patch {
        /// Patch length a [m].
        length: f64,
    },
}

impl LoadWindow {
    /// The window for a contact length a [m]: a patch for `a > 0`, else the cell.
    pub fn from_contact_length(length: f64) -> Self {
        if length > 0.0 {
            LoadWindow::Patch { length }
        } else {
            LoadWindow::Cell
        }
    }
}

/// Everything about one passage except the vehicle and the road's elevations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassageConfig {
    /// Vehicle speed v [m/s] (> 0).
    pub speed: f64,
    /// Road sample spacing Δx [m] (> 0).
    pub spacing: f64,
    /// Road samples N on the ring (the lap is `N Δx` long).
    pub samples: usize,
    /// The load window.
    pub window: LoadWindow,
    /// Gravitational acceleration g [m/s²] for the static wheel loads (lap statistics).
    pub gravity: f64,
    /// How the wheels meet the road: unilateral (lift-off possible) or the paper's glued
    /// bilateral contact.
    pub contact: ContactLaw,
    /// Options of the event-aware integrator (general path; ignored by the exact path).
    pub options: Options,
    /// Steady-state search: relative residual at which the lap start repeats and most laps.
    pub steady: SteadySettings,
}

impl PassageConfig {
    /// Checks the values (positive finite speed, spacing and tolerance, at least 4 samples and
    /// one lap, finite gravity, patch length positive and finite).
    pub fn validate(&self) -> Result<(), PassageError> {
        let bad = |name, value, requirement| {
            Err(PassageError::InvalidConfig {
                name,
                value,
                requirement,
            })
        };
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return bad("speed", self.speed, "must be positive and finite");
        }
        if !(self.spacing.is_finite() && self.spacing > 0.0) {
            return bad("spacing", self.spacing, "must be positive and finite");
        }
        if self.samples < 4 {
            return bad("samples", self.samples as f64, "must be at least 4");
        }
        if !self.gravity.is_finite() {
            return bad("gravity", self.gravity, "must be finite");
        }
        if !(self.steady.tol.is_finite() && self.steady.tol > 0.0) {
            return bad("steady.tol", self.steady.tol, "must be positive and finite");
        }
        if self.steady.max_periods == 0 {
            return bad("steady.max_periods", 0.0, "must be at least 1");
        }
        if let LoadWindow::Patch { length } = self.window
            && !(length.is_finite() && length > 0.0)
        {
            return bad("window.length", length, "must be positive and finite");
        }
        let period = self.period();
        if !(period.is_finite() && period > 0.0) {
            return bad(
                "period",
                period,
                "the lap N·Δx/v must be positive and finite",
            );
        }
        Ok(())
    }

    /// Half-width [m] of the load window: `a/2` for a patch, `Δx/2` for a cell.
    pub fn half_width(&self) -> f64 {
        match self.window {
            LoadWindow::Patch { length } => 0.5 * length,
            LoadWindow::Cell => 0.5 * self.spacing,
        }
    }

    /// Duration of one lap `N Δx / v` [s].
    pub fn period(&self) -> f64 {
        self.samples as f64 * self.spacing / self.speed
    }
}
