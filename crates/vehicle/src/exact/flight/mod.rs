//! The exact path of the lumped quarter car under unilateral contact: the piecewise-linear
//! car of [`super::ExactQuarterCar`] with the flight mode of
//! [`crate::hybrid::LumpedFlightModel`], propagated in closed form.
//!
//! # Model (the same physics as the general path's flight model)
//! Displacements from static equilibrium, `x = y − u`, `w = ẏ − u̇`, static load `S = m g`.
//! - **Contact**: the car of [`super::ExactQuarterCar`]; the total contact force is
//!   `N = S − F` (`F = c x + d(1 + sζ) w + sR` slipping, `F = −m ü` sticking).
//! - **Lift-off** where `N` falls through zero (`F` reaches `S`): the suspension's massless road
//!   end leaves the road and the element unloads at its free length `x_free = S/c`.
//! - **Flight**: the mass falls under gravity alone, `ÿ = −g` (`m ÿ = −S`): in relative
//!   coordinates on a half knot interval `x(τ)` is a cubic (ballistic quadratic minus the cubic
//!   road). The road receives nothing: the cell mean from momentum is `F = S`, load 0.
//! - **Landing** where `min(x_free − x, N_g)` rises through zero, `N_g = S − F_g(x, w)` the
//!   force the element would carry glued (slip law of `sgn(w)`; spring and damper only at
//!   `w = 0`): a root of a cubic, per piece of constant `sgn(w)` (the pieces split at the roots
//!   of the quadratic `w`). The element then takes the mode of `sgn(w)` (sticking where its
//!   friction holds at `w = 0`).
//!
//! # Method
//! Each half knot interval is cut into pieces no longer than [`super::MAX_SUBINTERVAL_FRACTION`]
//! of the slip modes' shortest half period (also for a car without friction and bilinear
//! damper), and at the probed positions. On a piece, every switching function is a closed form
//! whose first or second derivative changes sign at most once (**assumption**, kept by the
//! piece length: `ẇ` and `N̈` are homogeneous solutions of the slip mode, zeros `π/ω_d` apart;
//! in flight `ẇ`, `δ̈` and `N̈_g` are linear), so its sign changes are found by splitting at the
//! derivatives' sign changes and polishing each monotone piece (bisection with Newton) to
//! `1e-13 (t + h)` in time.
//!
//! The lap map's Jacobian carries the flight flow `[[1, τ], [0, 1]]`, the identity at lift-off
//! (the vector field is continuous there: `F = S`), and at a landing on `x = x_free` the
//! saltation `[[1, 0], [N_g/(m w), 1]]` (the acceleration jumps by `N_g/m`); the steady lap takes
//! Newton steps on it as [`super::ExactQuarterCar::steady_lap`] does.

use super::{ExactError, ExactQuarterCar, Mode, RoadView};
use crate::QuarterCar;
use crate::steady::Convergence;

mod clean;
mod lap;
mod roots;
mod segment;
mod steady;

/// State of the lumped car at a lap start under unilateral contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightState {
    /// Body displacement y [m] from static equilibrium.
    pub y: f64,
    /// Body velocity ẏ [m/s].
    pub ydot: f64,
    /// The suspension's mode (in flight: the mode before the lift-off, for the record).
    pub mode: Mode,
    /// True while the suspension's road end is off the road.
    pub flight: bool,
}

/// What changed at a contact event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactEventKind {
    /// The total contact force fell through zero: the flight begins.
    LiftOff,
    /// The end at free length met the road with the element pressing: the flight ends.
    Landing,
}

/// One lift-off or landing of a lap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactEvent {
    /// Time since the lap start [s].
    pub t: f64,
    /// Lift-off or landing.
    pub kind: ContactEventKind,
}

/// The motion at one probed wheel position (see [`ExactFlightQuarterCar::drive_lap`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightProbe {
    /// Time since the lap start [s].
    pub t: f64,
    /// Body displacement y [m].
    pub y: f64,
    /// Body velocity ẏ [m/s].
    pub ydot: f64,
    /// Whether the car flies there.
    pub flight: bool,
}

/// One lap under unilateral contact.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightLap {
    /// Mean suspension force F̄_i [N] over cell `[x_i − Δx/2, x_i + Δx/2]` (tension positive, from
    /// momentum; `S` over a cell in flight: the road receives `S − F̄_i = 0`).
    pub loads: Vec<f64>,
    /// State at the lap start (after reconciling the mode and the contact with the road).
    pub start_state: FlightState,
    /// State at the lap end.
    pub end_state: FlightState,
    /// Lift-offs and landings, in time order.
    pub contact_events: Vec<ContactEvent>,
    /// Mode switches of every kind (suspension and contact).
    pub events: usize,
    /// Pieces propagated.
    pub substeps: usize,
    /// The motion at the probed positions, in the positions' order.
    pub probes: Vec<FlightProbe>,
    /// Lap duration `N Δx / v` [s].
    pub duration: f64,
    /// Jacobian `∂(y, ẏ)_end / ∂(y, ẏ)_start` of the lap map (row-major).
    pub jacobian: [[f64; 2]; 2],
    /// Displacement scale [m]: max |y − u| at the midpoints plus max |u| at the knots.
    pub scale_y: f64,
    /// Velocity scale [m/s]: max |ẏ| at the midpoints.
    pub scale_ydot: f64,
    /// Estimated rounding noise of the end state relative to the scales [-].
    pub round_off_floor: f64,
}

impl FlightProbe {
    /// A placeholder, overwritten by the lap at each probe's index.
    pub(super) const BLANK: Self = Self {
        t: 0.0,
        y: 0.0,
        ydot: 0.0,
        flight: false,
    };
}

impl FlightLap {
    /// A placeholder (no loads, no probes) for a lap to overwrite.
    pub(super) fn blank() -> Self {
        let state = FlightState {
            y: 0.0,
            ydot: 0.0,
            mode: Mode::Stick,
            flight: false,
        };
        Self {
            loads: Vec::new(),
            start_state: state,
            end_state: state,
            contact_events: Vec::new(),
            events: 0,
            substeps: 0,
            probes: Vec::new(),
            duration: 0.0,
            jacobian: [[0.0; 2]; 2],
            scale_y: 0.0,
            scale_ydot: 0.0,
            round_off_floor: 0.0,
        }
    }
}

/// A lap driven in periodic steady state under unilateral contact.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyFlightLap {
    /// The periodic lap (its `start_state` is the periodic state).
    pub lap: FlightLap,
    /// Relative residual `max(|Δy|/Y, |Δẏ|/Ẏ)` of the lap (the scales of [`FlightLap`]).
    pub residual: f64,
    /// Laps driven in total.
    pub laps: usize,
    /// Met the tolerance or stalled at the round-off floor.
    pub convergence: Convergence,
}

impl SteadyFlightLap {
    /// A placeholder (a blank lap, no laps driven) for the workspace to overwrite.
    pub(crate) fn blank() -> Self {
        Self {
            lap: FlightLap::blank(),
            residual: f64::INFINITY,
            laps: 0,
            convergence: Convergence::Converged,
        }
    }
}

/// The exact propagator of the lumped quarter car with its flight mode at one speed, knot
/// spacing and gravity.
#[derive(Debug, Clone)]
pub struct ExactFlightQuarterCar {
    car: ExactQuarterCar,
    damping: f64,
    bilinear: f64,
    gravity: f64,
    static_load: f64,
    x_free: f64,
    /// Pieces per half knot interval and their length [s].
    pieces: usize,
    piece_len: f64,
    /// Per slip mode, `‖A²‖∞ e^{‖A‖∞ h_p}` (`h_p` the piece length): times `‖ξ‖∞` at a piece's
    /// start, a bound of `‖ξ''‖∞ = ‖A² e^{Aτ} ξ‖∞` over the piece (see [`clean`]).
    curvature: [f64; 2],
}

impl ExactFlightQuarterCar {
    /// The propagator for `car` at `speed` [m/s] over knots `spacing` [m] apart under `gravity`
    /// [m/s²]. Errors: those of [`ExactQuarterCar::new`], and a static load `m g` that is not
    /// positive and finite.
    pub fn new(
        car: &QuarterCar,
        speed: f64,
        spacing: f64,
        gravity: f64,
    ) -> Result<Self, ExactError> {
        let exact = ExactQuarterCar::new(car, speed, spacing)?;
        let static_load = car.mass * gravity;
        if !(static_load.is_finite() && static_load > 0.0) {
            return Err(ExactError::InvalidParameter {
                name: "static load m g",
                value: static_load,
                requirement: "positive and finite",
            });
        }
        let s = &car.suspension;
        let m = car.mass;
        let shortest_half_period = [1.0, -1.0]
            .iter()
            .map(|sign| {
                let alpha = 0.5 * s.slip_damping(*sign) / m;
                let wd2 = s.stiffness / m - alpha * alpha;
                if wd2 > 0.0 {
                    std::f64::consts::PI / wd2.sqrt()
                } else {
                    f64::INFINITY
                }
            })
            .fold(f64::INFINITY, f64::min);
        let ratio = exact.half / (super::MAX_SUBINTERVAL_FRACTION * shortest_half_period);
        let pieces = if ratio > 1.0 {
            ratio.ceil().min(1e9) as usize
        } else {
            1
        };
        let piece_len = exact.half / pieces as f64;
        let curvature = [0, 1].map(|k| clean::curvature(exact.slip[k].a, exact.b, piece_len));
        Ok(Self {
            damping: s.damping,
            bilinear: s.bilinear,
            gravity,
            static_load,
            x_free: static_load / s.stiffness,
            curvature,
            piece_len,
            pieces,
            car: exact,
        })
    }

    /// The suspension's free length `x_free = S/c` [m] from static equilibrium.
    pub fn free_length(&self) -> f64 {
        self.x_free
    }

    /// The static load `S = m g` [N].
    pub fn static_load(&self) -> f64 {
        self.static_load
    }

    /// Pieces per half knot interval of the event search (at least 1).
    pub fn subintervals(&self) -> usize {
        self.pieces
    }

    /// Lap duration `N Δx / v` [s] on `road`.
    pub fn lap_duration(&self, road: RoadView<'_>) -> f64 {
        self.car.lap_duration(road)
    }

    /// The glued law's damping `d(1 + σζ)` [N s/m] and friction `σR` [N] at the sign `σ` of a
    /// flight's relative velocity `w` [m/s] (`σ = 0` at `w = 0`: `d` and no friction).
    pub(super) fn glued_law(&self, w: f64) -> (f64, f64) {
        let sigma = if w == 0.0 { 0.0 } else { w.signum() };
        (
            self.damping * (1.0 + sigma * self.bilinear),
            sigma * self.car.friction,
        )
    }

    /// The jet of the landing gap `x_free − x` from `(x, w, ẇ, ẅ)`.
    pub(super) fn landing_gap(&self, st: [f64; 4]) -> [f64; 3] {
        [self.x_free - st[0], -st[1], -st[2]]
    }
}
