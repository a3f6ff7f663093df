//! The quarter car and the half car as piecewise-smooth systems for
//! [`washboard_integrator`], over any road at constant speed `v`; periodic steady states, and the
//! steady-state analysis on a harmonic road (a lap's loads on a ring: `washboard-passage`).
//!
//! Absolute coordinates: quarter car `(y, ẏ)`, half car `(z, ż, θ, θ̇)`. The road enters through
//! `u(X)` and `u̇ = v·du/dx`; while a friction element sticks (`w = 0`) the body follows the road
//! there, which needs the road's curvature `ü = v²·d²u/dx²` ([`RoadCurvature`]). Wheel positions:
//! `X = v t` (quarter car), `X + s_f` front and `X − s_r` rear (half car). Sign conventions as in
//! the crate docs: `F` positive in tension, `m ÿ = −F`.
//!
//! Modes: each suspension element is in [`WheelMode::SlipPositive`] (`w > 0`), [`WheelMode::SlipNegative`]
//! (`w < 0`) or [`WheelMode::Stick`] (only when `R > 0`). The switching function of a slipping
//! element is `w`; of a sticking one `|f| − R`, `f` the friction force needed to hold `w = 0`. At
//! `w = 0` the element sticks when `|f| ≤ R`, else slips in the direction of `f`. An element with
//! `ζ = 0` and `R = 0` is smooth and has no events.
//!
//! ## References
//! - Vogt, Hetzler & Seemann, PAMM 11 (2011) 343–344 (the models).
//! - Den Hartog, Trans. ASME 53 (1931) 107–115 (forced vibration with Coulomb and viscous damping).

use crate::Suspension;
use washboard_integrator::Direction;
use washboard_road::{HarmonicRoad, PeriodicCubicSpline, RoadProfile};

pub mod contact;
mod half;
mod harmonic;
mod lumped_flight;
mod periodic;
mod quarter;
mod wheeled_half;
mod wheeled_quarter;

pub use contact::{AxleMode, FlightCount, count_flights, free_length};
pub use half::{HalfCarModel, MAX_MODE_SWEEPS};
pub use harmonic::{HarmonicSteadyState, Regime, harmonic_steady_state};
pub use lumped_flight::LumpedFlightModel;
pub use periodic::{
    MAX_STEPS_PER_PERIOD, SteadySettings, SteadyState, check_stiffness, periodic_steady_state,
};
pub use quarter::QuarterCarModel;
pub use wheeled_half::{WheeledHalfModel, wheeled_half_static_loads};
pub use wheeled_quarter::WheeledQuarterModel;

/// Errors of the hybrid vehicle models (the crate's one [`crate::VehicleError`]).
pub use crate::VehicleError as HybridError;

/// A road that also gives its curvature `d²u/dx²` [1/m] (needed while an element sticks).
pub trait RoadCurvature: RoadProfile {
    /// Curvature `d²u/dx²` [1/m] at `x` [m].
    fn curvature(&self, x: f64) -> f64;

    /// The first knot strictly after `x` [m] where `d³u/dx³` jumps (a spline's breakpoint), or
    /// `None` for a smooth road. Integrators stop there instead of stepping across.
    fn next_knot(&self, _x: f64) -> Option<f64> {
        None
    }

    /// Elevation u [m] and slope du/dx [-] at `x` [m]: the values of the two calls, in one
    /// lookup where the road has one (a spline).
    #[inline]
    fn elevation_and_slope(&self, x: f64) -> (f64, f64) {
        (self.elevation(x), self.slope(x))
    }

    /// Elevation u [m], slope du/dx [-] and curvature d²u/dx² [1/m] at `x` [m]: the values of
    /// the three calls, in one lookup where the road has one (a spline).
    #[inline]
    fn elevation_slope_curvature(&self, x: f64) -> (f64, f64, f64) {
        (self.elevation(x), self.slope(x), self.curvature(x))
    }
}

impl RoadCurvature for HarmonicRoad {
    fn curvature(&self, x: f64) -> f64 {
        let k = self.wavenumber();
        -self.amplitude * k * k * (k * x + self.phase).cos()
    }
}

impl RoadCurvature for PeriodicCubicSpline {
    fn curvature(&self, x: f64) -> f64 {
        PeriodicCubicSpline::curvature(self, x)
    }

    #[inline]
    fn elevation_and_slope(&self, x: f64) -> (f64, f64) {
        PeriodicCubicSpline::elevation_and_slope(self, x)
    }

    #[inline]
    fn elevation_slope_curvature(&self, x: f64) -> (f64, f64, f64) {
        PeriodicCubicSpline::elevation_slope_curvature(self, x)
    }

    fn next_knot(&self, x: f64) -> Option<f64> {
        let h = self.spacing();
        let mut k = ((x / h).floor() + 1.0) * h;
        if k <= x {
            k += h;
        }
        Some(k)
    }
}

/// The first time after `t` [s] when a wheel at `v t + offset` reaches a knot of `road`.
fn next_knot_time<R: RoadCurvature + ?Sized>(
    road: &R,
    speed: f64,
    offset: f64,
    t: f64,
) -> Option<f64> {
    if speed <= 0.0 {
        return None;
    }
    let x = speed * t + offset;
    let mut knot = road.next_knot(x)?;
    let mut tk = (knot - offset) / speed;
    // a knot at (or, by rounding, just before or a few ulps after) t is the one just reached:
    // take the following knot then
    while tk - t <= 64.0 * f64::EPSILON * t.abs() {
        knot = road.next_knot(knot)?;
        tk = (knot - offset) / speed;
    }
    Some(tk)
}

/// Mode of one suspension element (the crate's one [`crate::ContactMode`]).
pub use crate::ContactMode as WheelMode;

fn check_suspension(s: &Suspension, what: &'static str) -> Result<(), HybridError> {
    let ok = |v: f64| v.is_finite() && v >= 0.0;
    if !(s.stiffness.is_finite() && s.stiffness > 0.0) {
        return Err(HybridError::InvalidParameter {
            name: what,
            value: s.stiffness,
            requirement: "stiffness positive and finite",
        });
    }
    for v in [
        s.damping,
        s.friction,
        s.bilinear.abs(),
        s.cubic_stiffness.abs(),
    ] {
        if !ok(v) {
            return Err(HybridError::InvalidParameter {
                name: what,
                value: v,
                requirement: "damping, friction, bilinear and cubic terms non-negative and finite",
            });
        }
    }
    if s.bilinear.abs() > 1.0 {
        // |ζ| > 1 makes the damper push the "wrong" way on one side
        return Err(HybridError::InvalidParameter {
            name: "bilinear ratio |ζ| ≤ 1",
            value: s.bilinear,
            requirement: "in [-1, 1] (both damping branches non-negative)",
        });
    }
    Ok(())
}

fn positive(name: &'static str, v: f64) -> Result<(), HybridError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(HybridError::InvalidParameter {
            name,
            value: v,
            requirement: "positive and finite",
        })
    }
}

/// Element force in a slip mode [N] (smooth extension of the mode's law beyond its region).
#[inline]
fn slip_force(s: &Suspension, mode: WheelMode, x: f64, w: f64) -> f64 {
    s.mode_force(mode, x, w)
}

#[inline]
fn is_smooth(s: &Suspension) -> bool {
    s.bilinear == 0.0 && s.friction == 0.0
}

/// The mode after `w` of an element reached 0 (`from` a slip mode) or its stick limit (`from`
/// stick), given the friction force `f` [N] needed to hold `w = 0`.
#[inline]
fn next_mode(s: &Suspension, from: WheelMode, f: f64) -> WheelMode {
    if s.friction == 0.0 {
        // no stick possible: the crossing reverses the slip
        return match from {
            WheelMode::SlipPositive => WheelMode::SlipNegative,
            WheelMode::SlipNegative => WheelMode::SlipPositive,
            WheelMode::Stick => {
                if f >= 0.0 {
                    WheelMode::SlipPositive
                } else {
                    WheelMode::SlipNegative
                }
            }
        };
    }
    if from != WheelMode::Stick && f.abs() <= s.friction {
        WheelMode::Stick
    } else if f > 0.0 {
        WheelMode::SlipPositive
    } else {
        WheelMode::SlipNegative
    }
}

/// The largest eigenvalue modulus [1/s] of `ξ'' + a ξ' + b ξ = 0` (`λ² + aλ + b = 0`).
fn scalar_rate(a: f64, b: f64) -> f64 {
    let alpha = 0.5 * a;
    let d2 = alpha * alpha - b;
    if d2 > 0.0 {
        alpha + d2.sqrt()
    } else {
        b.max(0.0).sqrt()
    }
}

/// The largest eigenvalue modulus [1/s] of a linearised car's first-order system matrix `a`.
/// A non-finite entry (a mass or inertia so small that its inverse overflows) is an infinitely
/// fast mode, so the stiffness check refuses the car instead of integrating forever; `None` where
/// the eigenvalues of a finite matrix are not finite.
fn fastest_mode<const D: usize>(a: &nalgebra::SMatrix<f64, D, D>) -> Option<f64> {
    if a.iter().any(|x| !x.is_finite()) {
        return Some(f64::INFINITY);
    }
    let rate = nalgebra::DMatrix::from_column_slice(D, D, a.as_slice())
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    rate.is_finite().then_some(rate)
}

/// The direction in which a suspension element's switching function `w` (its relative
/// velocity) can cross zero in `mode`: falling out of positive slip, rising out of negative slip
/// or stick; never for a smooth element (no friction, symmetric damper: no event).
fn suspension_direction(s: &Suspension, mode: WheelMode) -> Direction {
    if is_smooth(s) {
        return Direction::Inactive;
    }
    match mode {
        WheelMode::SlipPositive => Direction::Falling,
        WheelMode::SlipNegative | WheelMode::Stick => Direction::Rising,
    }
}

/// The stiffer of the two slip branches' damping `d(1 + |ζ|)` [N s/m] (the faster mode).
fn max_damping(s: &Suspension) -> f64 {
    s.damping * (1.0 + s.bilinear.abs())
}
