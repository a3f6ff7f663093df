//! Exact per-knot-interval propagation of the quarter car over a periodic cubic-spline road (the fast path).
//!
//! # Model
//! The quarter car (`m ÿ = −F`) with a linear spring (`c₃ = 0`, checked) and the element law
//! `F = c·(y − u) + d·(w + ζ|w|) + R·sgn(w)`, `w = ẏ − u̇`, drives at constant speed `v` [m/s]
//! over a ring whose elevation is a cubic polynomial on each knot interval
//! (`u(x_i + s) = a + b s + c s² + d s³`, `s ∈ [0, Δx]`, e.g. a
//! [`washboard_road::PeriodicCubicSpline`]). The wheel is at `X = v t`; the lap starts at knot 0
//! at `t = 0` and lasts `T = N Δx / v`.
//!
//! # Method
//! Each knot interval is propagated in two half steps (knot → midpoint → knot) of duration
//! `h = Δx / (2v)`. On a half step the road is a cubic in time, `u(τ) = p₀ + p₁τ + p₂τ² + p₃τ³`,
//! so in every mode the motion is linear with polynomial forcing and is propagated exactly, in
//! relative coordinates `x = y − u`, `w = ẋ`:
//! - **slip** with sign `s = sgn(w)`: `ẍ + a_s ẋ + (c/m) x = −ü − sR/m`, `a_s = d(1 + sζ)/m`.
//!   The forcing `−ü − sR/m` is linear in τ, so `x_p = e₀ + e₁τ` is an exact particular solution
//!   (`e₁ = −6p₃ m/c`, `e₀ = (−2p₂ − sR/m − a_s e₁) m/c`), and `ξ = (x − x_p, ẋ − ẋ_p)` obeys
//!   `ξ' = Aξ`, `A = [[0, 1], [−c/m, −a_s]]`: `ξ(τ) = e^{Aτ} ξ(0)`. The matrix exponential is
//!   `e^{−ατ}(C·I + S·(A + αI))` with `α = a_s/2`, `δ² = α² − c/m`, `C = cosh(δτ)`,
//!   `S = sinh(δτ)/δ` (cos/sin for `δ² < 0`, their power series in `δ²τ²` near critical damping,
//!   so under-, critically and over-damped and `d = 0` are all exact to round-off). `e^{Ah}` is
//!   computed once per mode in [`ExactQuarterCar::new`].
//! - **stick** (`w = 0`, friction force `f ∈ [−R, R]`): `x = x_s` stays constant, `ẏ = u̇`, and
//!   the friction force needed is `f = −m ü − c x_s` (from `m ü = −F = −(c x_s + f)`), linear in
//!   τ on a half step, so the exit time (`|f|` reaching `R`) is closed form; the contact slips
//!   afterwards in the direction `sgn(f)`.
//! - **events**: in slip the switching function is `s·w(τ)`. A half step's end value and the
//!   signs of `ẇ` at both ends are checked; where `ẇ` turns back towards zero inside the step the
//!   interior extremum is located (on the closed form) and tested too, so two crossings in one
//!   half step are not missed. **Assumption:** `ẇ` changes sign at most once per searched
//!   interval. In a slip mode `ẇ` is `e^{−αt}` times a sinusoid of the damped frequency `ω_d`
//!   (or, over- and critically damped, has at most one zero), so its zeros are `π/ω_d` apart:
//!   [`ExactQuarterCar::new`] checks the half step `Δx/(2v)` against that and, where it is longer
//!   than [`MAX_SUBINTERVAL_FRACTION`] of the shortest `π/ω_d` (very low speed, coarse sampling),
//!   splits every half step into [`ExactQuarterCar::subintervals`] equal pieces, each searched
//!   alone (still exact; reported in [`LapStats::subintervals`]). Roots are located by
//!   safeguarded Newton (bisection fallback) on the closed form to `1e-13·(t + h)` in time. At a
//!   root the model decides: stick if `|f| ≤ R` there, else slip in the direction `sgn(f)`. More
//!   than [`MAX_EVENTS_PER_HALF_STEP`] switches within one searched interval is reported as
//!   [`ExactError::Zeno`].
//!
//! # Outputs
//! - **Loads**: road sample `i` is loaded by the mean force over the time the wheel crosses the
//!   cell `[x_i − Δx/2, x_i + Δx/2]`, `F̄_i = −m (ẏ(t_{i+½}) − ẏ(t_{i−½})) / (Δx/v)`, exact in
//!   every mode (momentum balance). The cell of sample 0 spans the lap's end and start: its left
//!   boundary value is this lap's last midpoint velocity (the same instant one lap earlier, which
//!   is exact for a periodic lap).
//! - **Force statistics** over the lap, weighted by time: mean (exact, from momentum), standard
//!   deviation (`∫F² dt` by the end-corrected trapezoid rule on every sub-step, using `F` and `Ḟ`
//!   at both ends: exact for cubics, error `O(h⁵ (F²)⁗)` per sub-step, about 1e-9 relative at 256
//!   samples per wavelength and `η ≈ 1`; smooth periodic contributions converge much faster), and
//!   the minimum (sub-step ends, both sides of every event, plus an interior minimum from the
//!   cubic Hermite interpolant of `F` where `Ḟ` changes sign from − to +: error `O(h⁴ F⁗)`).
//! - **Periodic steady state** ([`ExactQuarterCar::steady_lap`]): laps are driven from a start
//!   state until the state at the lap start repeats. Each lap also returns the lap map's
//!   Jacobian (product of the sub-step transition matrices; saltation `diag(1, ẇ⁺/ẇ⁻)` at a slip
//!   reversal, projection `diag(1, 0)` on sticking); a Newton step on the fixed point
//!   `z = P(z)` is tried after every lap and kept only while it reduces the residual (otherwise
//!   the plain lap map is iterated). For the linear car the lap map is affine and the second lap
//!   is already periodic to round-off.
//!   A residual that stops decreasing at the lap's round-off floor ([`Lap::round_off_floor`])
//!   above the tolerance is accepted as [`Convergence::Stalled`] (see [`crate::steady`]); a lap
//!   that does not close is [`ExactError::NotPeriodic`] with the diagnosis and the last
//!   residuals.
//!   When the periodic lap is probed ([`ExactQuarterCar::steady_trace_lap`]), the laps before it
//!   skip the loads and force statistics (only the returned lap's are used; an unprobed lap that
//!   turns out periodic is driven again), which changes no result.
//!
//! ## References
//! - C. Moler, C. Van Loan, *Nineteen dubious ways to compute the exponential of a matrix,
//!   twenty-five years later*, SIAM Review 45 (2003): closed forms for 2×2 exponentials.
//! - J. P. Den Hartog, *Forced vibrations with combined Coulomb and viscous friction*,
//!   Trans. ASME 53 (1931), APM-53-9: stick and non-stop motion (the tests' reference).
//! - R. I. Leine, H. Nijmeijer, *Dynamics and Bifurcations of Non-Smooth Mechanical Systems*,
//!   Springer 2004, ch. 3: saltation matrices.

use crate::steady::Convergence;
use washboard_road::PeriodicCubicSpline;

mod events;
pub mod flight;
mod lap;
mod linalg;
mod probes;
pub(crate) use probes::locate as locate_probe;
mod propagator;
mod road_table;
mod steady_lap;

use linalg::Mat2;

/// The most mode switches allowed within one half knot interval before the lap is abandoned as
/// Zeno-like (an accumulation of switches); physical stick–slip switches far less often.
pub const MAX_EVENTS_PER_HALF_STEP: usize = 64;

/// Errors of the exact quarter-car path (the crate's one [`crate::VehicleError`]).
pub use crate::VehicleError as ExactError;

/// Contact mode of the suspension element (the crate's one [`crate::ContactMode`]).
pub use crate::ContactMode as Mode;

/// State of the quarter car at a lap start: displacement, velocity and contact mode.
///
/// The mode lets a sticking state survive a warm start. At the lap start it is reconciled with
/// the road: a slip mode follows the sign of `w = ẏ − u̇` when `w ≠ 0`; a stick state has its
/// velocity set to `u̇` (projection onto the stick constraint) and slips in the direction of the
/// needed friction force if that exceeds `R`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Body displacement y [m] from static equilibrium.
    pub y: f64,
    /// Body velocity ẏ [m/s].
    pub ydot: f64,
    /// Contact mode.
    pub mode: Mode,
}

impl State {
    /// The body at rest at displacement `y` [m] (`ẏ = 0`), mode chosen at the lap start from the
    /// road (`SlipNegative` is only a placeholder for `w = −u̇`).
    pub fn at_rest(y: f64) -> Self {
        Self {
            y,
            ydot: 0.0,
            mode: Mode::SlipNegative,
        }
    }
}

/// A borrowed view of a periodic piecewise-cubic road: `u(x_i + s) = a + b s + c s² + d s³`,
/// `s ∈ [0, Δx]`, `x_i = i Δx`, for `[a, b, c, d] = coefficients[i]` ([m], [-], [1/m], [1/m²]).
#[derive(Debug, Clone, Copy)]
pub struct RoadView<'a> {
    coefficients: &'a [[f64; 4]],
    spacing: f64,
}

impl<'a> RoadView<'a> {
    /// A view of `coefficients` (one row per knot interval) at knot spacing `spacing` [m].
    /// Errors: no intervals, a non-finite coefficient, a spacing that is not positive and finite.
    pub fn new(coefficients: &'a [[f64; 4]], spacing: f64) -> Result<Self, ExactError> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(ExactError::InvalidParameter {
                name: "spacing",
                value: spacing,
                requirement: "positive and finite",
            });
        }
        if coefficients.is_empty() {
            return Err(ExactError::EmptyRoad);
        }
        for (interval, row) in coefficients.iter().enumerate() {
            for (index, &value) in row.iter().enumerate() {
                if !value.is_finite() {
                    return Err(ExactError::NonFiniteRoad {
                        interval,
                        index,
                        value,
                    });
                }
            }
        }
        Ok(Self {
            coefficients,
            spacing,
        })
    }

    /// The view of a periodic cubic spline's coefficients (always valid: the spline checks them).
    pub fn from_spline(spline: &'a PeriodicCubicSpline) -> Self {
        Self {
            coefficients: spline.coefficients(),
            spacing: spline.spacing(),
        }
    }

    /// Per-interval coefficients `[a, b, c, d]`.
    pub fn coefficients(&self) -> &'a [[f64; 4]] {
        self.coefficients
    }

    /// Knot spacing Δx [m].
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Number of knot intervals N.
    pub fn len(&self) -> usize {
        self.coefficients.len()
    }

    /// Always `false` for a constructed view (it has at least one interval).
    pub fn is_empty(&self) -> bool {
        self.coefficients.is_empty()
    }

    /// Ring length `N Δx` [m].
    pub fn ring_length(&self) -> f64 {
        self.coefficients.len() as f64 * self.spacing
    }
}

impl<'a> From<&'a PeriodicCubicSpline> for RoadView<'a> {
    fn from(spline: &'a PeriodicCubicSpline) -> Self {
        Self::from_spline(spline)
    }
}

/// Counters of one lap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LapStats {
    /// Sub-steps propagated (at least two per knot interval; one more per event).
    pub substeps: usize,
    /// Mode switches (slip reversals, stick entries and stick exits).
    pub events: usize,
    /// Stick entries.
    pub sticks: usize,
    /// Sub-intervals per half knot interval of the event search
    /// ([`ExactQuarterCar::subintervals`]; 1 unless the half interval was split).
    pub subintervals: usize,
}

/// One sample of the motion (see [`ExactQuarterCar::trace_lap`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TracePoint {
    /// Wheel position x [m] on the ring.
    pub x: f64,
    /// Time since the lap start [s].
    pub t: f64,
    /// Body displacement y [m].
    pub y: f64,
    /// Body velocity ẏ [m/s].
    pub ydot: f64,
    /// Element force F [N] (tension positive); at an event instant the value of the mode that
    /// holds just after it.
    pub force: f64,
    /// Mode at that instant.
    pub mode: Mode,
}

/// The result of one lap.
#[derive(Debug, Clone, PartialEq)]
pub struct Lap {
    /// Mean force F̄_i [N] over cell `i = [x_i − Δx/2, x_i + Δx/2]`, N values, F sign convention
    /// (tension positive; the road is pressed where F < 0).
    pub loads: Vec<f64>,
    /// State at the lap start (after reconciling the mode with the road).
    pub start_state: State,
    /// State at the lap end (knot N = knot 0).
    pub end_state: State,
    /// Counters.
    pub stats: LapStats,
    /// Time-weighted mean of F over the lap [N] (exact: `−m (ẏ_end − ẏ_start)/T`; NaN on a lap
    /// without loads or from a propagator [`ExactQuarterCar::without_force_statistics`]).
    pub force_mean: f64,
    /// Time-weighted standard deviation of F over the lap [N] (NaN as `force_mean`).
    pub force_std: f64,
    /// Minimum of F over the lap [N] (NaN as `force_mean`).
    pub force_min: f64,
    /// Lap duration T = N Δx / v [s].
    pub duration: f64,
    /// Jacobian `∂(y, ẏ)_end / ∂(y, ẏ)_start` of the lap map (row-major).
    pub jacobian: [[f64; 2]; 2],
    /// Displacement scale of the lap [m]: max |y − u| at the midpoints plus max |u| at the knots.
    pub scale_y: f64,
    /// Velocity scale of the lap [m/s]: max |ẏ| at the midpoints.
    pub scale_ydot: f64,
    /// Estimated rounding noise of the end state relative to the scales above [-] (the same
    /// norm as [`SteadyLap::residual`]): the residual below which a steady-state search cannot
    /// go (see [`crate::steady`]).
    pub round_off_floor: f64,
}

impl Lap {
    /// A placeholder lap (no loads, zero states) for [`Lap`]-reusing drivers to overwrite.
    pub(crate) fn blank() -> Self {
        let rest = State::at_rest(0.0);
        Self {
            loads: Vec::new(),
            start_state: rest,
            end_state: rest,
            stats: LapStats::default(),
            force_mean: f64::NAN,
            force_std: f64::NAN,
            force_min: f64::NAN,
            duration: 0.0,
            jacobian: [[0.0; 2]; 2],
            scale_y: 0.0,
            scale_ydot: 0.0,
            round_off_floor: 0.0,
        }
    }
}

/// A lap driven in periodic steady state.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyLap {
    /// The periodic lap (its loads count for the road update); its `start_state` is the
    /// periodic state.
    pub lap: Lap,
    /// Relative residual `max(|Δy|/Y, |Δẏ|/Ẏ)` between the lap's end and start states, with `Y`
    /// and `Ẏ` the lap's scales of displacement (max |y − u| at midpoints plus max |u| at knots)
    /// and velocity (max |ẏ| at midpoints).
    pub residual: f64,
    /// Laps driven in total (including the returned one).
    pub laps: usize,
    /// Whether the tolerance was met or the residual stalled at its round-off floor (then the
    /// caller records [`Convergence::warning`]).
    pub convergence: Convergence,
}

impl SteadyLap {
    /// A placeholder (a blank lap, no laps driven) for the workspace to overwrite.
    pub(crate) fn blank() -> Self {
        Self {
            lap: Lap::blank(),
            residual: f64::INFINITY,
            laps: 0,
            convergence: Convergence::Converged,
        }
    }
}

/// Reusable storage of the exact steady lap ([`ExactQuarterCar::steady_trace_lap_into`]): the
/// periodic lap with its loads, the trace at the probed positions and the probes' sort
/// buffers. Empty when made; sized by the first lap, after which a lap of the same ring and
/// probe count allocates nothing.
#[derive(Debug, Clone)]
pub struct LapWorkspace {
    steady: SteadyLap,
    trace: Vec<TracePoint>,
    /// The probes of the last positions asked for (made again only when they change).
    probes: probes::ProbeCache,
    /// The road's terms of the last search (made again by each).
    table: road_table::RoadTable,
    /// The periodic lap of the last flight-mode search
    /// ([`flight::ExactFlightQuarterCar::steady_lap_into`]).
    flight: flight::SteadyFlightLap,
}

impl Default for LapWorkspace {
    fn default() -> Self {
        Self::new()
    }
}

impl LapWorkspace {
    /// An empty workspace.
    pub fn new() -> Self {
        Self {
            steady: SteadyLap::blank(),
            trace: Vec::new(),
            probes: probes::ProbeCache::default(),
            table: road_table::RoadTable::default(),
            flight: flight::SteadyFlightLap::blank(),
        }
    }

    /// The steady lap of the last successful [`ExactQuarterCar::steady_trace_lap_into`] (a
    /// placeholder before the first; unspecified after an error).
    pub fn steady(&self) -> &SteadyLap {
        &self.steady
    }

    /// Its trace at the probed positions, in the positions' order.
    pub fn trace(&self) -> &[TracePoint] {
        &self.trace
    }

    /// The periodic lap of the last successful
    /// [`flight::ExactFlightQuarterCar::steady_lap_into`] (a placeholder before the first;
    /// unspecified after an error).
    pub fn flight(&self) -> &flight::SteadyFlightLap {
        &self.flight
    }
}

/// One slip mode's constants.
#[derive(Debug, Clone, Copy)]
struct SlipMode {
    /// s = ±1.
    sign: f64,
    /// Damping d(1 + sζ) [N s/m].
    damping: f64,
    /// a_s = d(1 + sζ)/m [1/s].
    a: f64,
    /// sR [N].
    friction: f64,
    /// sR/m [m/s²].
    friction_accel: f64,
    /// e^{A h}.
    phi: Mat2,
}

/// Internal mode: slip index (0: w > 0, 1: w < 0) or stick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum M {
    Slip(usize),
    Stick,
}

impl M {
    fn public(self) -> Mode {
        match self {
            M::Slip(0) => Mode::SlipPositive,
            M::Slip(_) => Mode::SlipNegative,
            M::Stick => Mode::Stick,
        }
    }
}

/// The exact propagator of a quarter car at one speed and knot spacing (caches the mode
/// exponentials `e^{A h}`, `h = Δx/(2v)`).
#[derive(Debug, Clone)]
pub struct ExactQuarterCar {
    mass: f64,
    stiffness: f64,
    friction: f64,
    speed: f64,
    spacing: f64,
    half: f64,
    /// c/m [1/s²].
    b: f64,
    /// m/c [s²].
    inv_b: f64,
    /// 1/m [1/kg].
    inv_mass: f64,
    slip: [SlipMode; 2],
    /// No events needed: ζ = 0 and R = 0 (both slip modes identical).
    smooth: bool,
    /// Equal sub-intervals per half step (1 unless the half step is too long for the event
    /// search, see [`ExactQuarterCar::subintervals`]).
    sub: usize,
    /// Their length `h / sub` [s].
    sub_len: f64,
    /// `e^{A sub_len}` of both slip modes (equal to `phi` when `sub = 1`).
    phi_sub: [Mat2; 2],
    /// Whether a lap with loads also integrates the force statistics (see
    /// [`ExactQuarterCar::without_force_statistics`]).
    force_statistics: bool,
}

/// The largest fraction of the shortest half period `π/ω_d` of the slip modes that one
/// sub-interval of the event search may last: the search assumes that `ẇ` changes sign at most
/// once per sub-interval, and the zeros of `ẇ = e^{−αt}(…)sin(ω_d t + …)` are exactly `π/ω_d`
/// apart, so any fraction below 1 keeps it true; 0.5 leaves a margin for the sign tests at the
/// ends. Over- and critically damped modes have at most one zero of `ẇ` anyway.
pub const MAX_SUBINTERVAL_FRACTION: f64 = 0.5;

/// Scalars of one half step's road: `ü(τ) = 2p₂ + 6p₃τ`.
#[derive(Debug, Clone, Copy)]
struct HalfRoad {
    p2: f64,
    p3: f64,
    /// u̇ at τ = 0 [m/s] (for the noise level of w).
    ud0: f64,
    /// Time of τ = 0 since the lap start [s].
    t0: f64,
    /// Position of τ = 0 [m].
    x0: f64,
}

/// Accumulators of one lap.
#[derive(Clone, Copy)]
struct Acc {
    stats: LapStats,
    f2: f64,
    fmin: f64,
    /// F and Ḟ at the current instant (one-sided, in the current mode).
    f: f64,
    fd: f64,
    jac: Mat2,
    /// Sums of squared rounding bounds of x [m²] and w [m²/s²] over the sub-steps (for
    /// [`Lap::round_off_floor`]).
    noise_x2: f64,
    noise_w2: f64,
}

/// The motion within a lap: relative coordinates and mode.
#[derive(Debug, Clone, Copy)]
struct Rel {
    x: f64,
    w: f64,
    mode: M,
}
