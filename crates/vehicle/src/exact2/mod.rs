//! Exact per-knot-interval propagation of the two-mass (wheeled) quarter car with a
//! piecewise-linear suspension and a unilateral tyre contact (the fast path of
//! [`crate::WheeledQuarterCar`]).
//!
//! # Model
//! Coordinates from static equilibrium, body `y_s`, wheel `y_u` [m] (state
//! `z = (y_s, ẏ_s, y_u, ẏ_u)`), wheel at `X = v t` on a ring whose elevation is a cubic on each
//! knot interval (as [`crate::exact`]):
//! - `m_s ÿ_s = −F`, `m_u ÿ_u = F − F_t`, suspension `F = c(y_s − y_u) + d(1 + sζ)w + sR` in
//!   slip with sign `s = sgn(w)`, `w = ẏ_s − ẏ_u` (linear spring, `c₃ = 0` checked); in stick
//!   `w = 0` and `F = c(y_s − y_u) + f` with the holding force `|f| ≤ R`;
//! - tyre dynamic force `F_t = c_t(y_u − u) + d_t(ẏ_u − u̇)`, static load `S = (m_s + m_u) g`,
//!   total tyre compression `δ = S/c_t − (y_u − u)`, total contact force
//!   `N = c_t δ + d_t δ̇ = S − F_t`;
//! - **contact** iff `δ > 0` and `N > 0`; in **flight** the tyre force is zero: `F_t` is replaced
//!   by `S` (`m_u ÿ_u = F − S`). With [`ContactLaw::Bilateral`](crate::ContactLaw) the wheel never
//!   leaves the road (the paper's glued contact).
//!
//! So there are six modes (slip+, slip−, stick) × (contact, flight), each a linear system
//! `ż = A z + d·q(τ) + r` with the road forcing `q = c_t u + d_t u̇` (a cubic in time on a half
//! knot interval; `d = e₄/m_u` in slip and `(0, 1/M, 0, 1/M)` in stick, `M = m_s + m_u`, zero in
//! flight) and a constant `r` (friction `±R`, and `−S` in flight). In stick the system keeps
//! `ẏ_s = ẏ_u` and `y_s − y_u` constant, both masses accelerating at `−F_t/M`, so the holding
//! force is `f = m_s F_t/M − c(y_s − y_u)` (`F_t = S` in flight).
//!
//! # Method
//! Each half knot interval `h = Δx/(2v)` is split into [`ExactWheeledQuarterCar::subintervals`]
//! equal pieces of length `L`. Per mode the matrix exponential `e^{AL}` and the exact responses
//! to the forcings `d·s^j` (j = 0..3) and `r` over `L` are computed once, from the exponential of
//! the 9×9 augmented matrix that appends the polynomial basis (Moler & Van Loan 2003, method
//! 10); a whole piece is then one 4×4 product and four vector updates. Within a piece (event
//! location, probes, the rest of a piece after an event) the motion is its Taylor series about
//! the piece's start, `z(a + s) = Σ_{j≤K} z⁽ʲ⁾(a) sʲ/j!` with `z⁽ʲ⁺¹⁾ = A z⁽ʲ⁾ + d q⁽ʲ⁾ + r δ_{j0}`,
//! exact to round-off because the piece is short against the fastest mode:
//! **`ρ L ≤ MAX_RHO_L`** with `ρ` the largest eigenvalue modulus of the six mode matrices (the
//! wheel-hop frequency `≈ √((c + c_t)/m_u)` for a usual car); the truncation error is below
//! `(ρL)^{K+1}/(K+1)! < 1e−19` ([`TAYLOR_TERMS`]).
//!
//! **Events.** Each mode has its switching functions, all affine in `z` plus a road polynomial:
//! `s·w` in slip (crossing zero: stick if `|f| ≤ R` there, else slip in the direction `sgn f`),
//! `R ∓ f` in stick (release), `N` in contact (lift-off), `−δ` and, for a damped tyre, `−N` in
//! flight (landing where both are ≤ 0). A piece's end values and the signs of the functions'
//! rates at both ends are checked; where a function's rate turns from falling to rising inside
//! the piece, or where the function comes within its change over the piece of zero, the Taylor
//! series is set up and the rate is sampled at [`RATE_SAMPLES`] interior points, each interior
//! minimum located and tested, so two crossings in one piece are not missed.
//! **Assumption:** each function's rate changes sign at most once between neighbouring sample
//! points. The rate is a combination of the modes' exponentials (moduli ≤ ρ, so its zeros from
//! an oscillatory pair are at least `π/ρ` apart, ≥ 6 sample spacings at `ρL ≤ 0.5`) plus the
//! road's quadratic forcing term. **Check:** where the sampled rate changes sign more than once
//! within one piece (the one-change-per-piece assumption of the 1-DoF path would have failed) the
//! piece is counted in [`WheeledLapStats::refined`]; roots are found between every pair of sign
//! changes either way. Roots are located by safeguarded Newton (bisection fallback) on the
//! Taylor polynomial to `1e-13·(t + h)` in time, the same tolerance as the 1-DoF stick events.
//! More than [`crate::exact::MAX_EVENTS_PER_HALF_STEP`] switches in one piece is
//! [`ExactError::Zeno`].
//!
//! # Outputs
//! - **Loads**: road sample `i` receives the mean dynamic tyre force over the time the wheel
//!   crosses its cell, exact from the total momentum `p = m_s ẏ_s + m_u ẏ_u`: `ṗ = −F_t` in
//!   contact and `ṗ = −S` in flight, so `F̄_i = −Δp/(Δx/v)` and a flight contributes `F_t = S`,
//!   i.e. a total contact force `N = S − F_t = 0`, automatically. Over a periodic lap the mean of
//!   `F_t` is zero (the mean of `N` is the whole weight `S`) to round-off.
//! - **Contact statistics**: lift-offs, the time in contact and the longest flight (a flight
//!   through the lap's end joins its start's on a periodic lap); the event log of the lap.
//! - **Steady state** ([`ExactWheeledQuarterCar::steady_lap`]): laps from a start state until the
//!   lap-start state repeats; the lap map's Jacobian (products of the transition matrices, with
//!   the saltation matrices `I + (f⁺ − f⁻) ℓᵀ/(ℓ·f⁻ + ∂g/∂t)` at events and the momentum
//!   projection on sticking) gives a Newton step on the fixed point, kept while it reduces the
//!   residual, as the 1-DoF path ([`crate::exact`]).
//!
//! ## References
//! - C. Moler, C. Van Loan, *Nineteen dubious ways to compute the exponential of a matrix,
//!   twenty-five years later*, SIAM Review 45 (2003).
//! - R. I. Leine, H. Nijmeijer, *Dynamics and Bifurcations of Non-Smooth Mechanical Systems*,
//!   Springer 2004, ch. 3: saltation matrices.

use crate::ContactMode;
use crate::steady::Convergence;
use nalgebra::{Matrix4, Vector4};

mod build;
mod lap;
mod search;
mod steady;
mod step;

pub use crate::VehicleError as ExactError;
pub use crate::exact::RoadView;
pub use steady::MAX_NEWTON_FAILURES;

/// The largest `ρ L` (largest eigenvalue modulus of the mode matrices times the piece length)
/// of one piece of the propagation and event search.
pub const MAX_RHO_L: f64 = 0.5;

/// Terms of the Taylor series within a piece (truncation `(ρL)^{K+1}/(K+1)! < 1e−19` at
/// [`MAX_RHO_L`]).
pub const TAYLOR_TERMS: usize = 16;

/// Interior points at which a switching function's rate is sampled where a piece is searched.
pub const RATE_SAMPLES: usize = 6;

/// State of the wheeled quarter car at a lap start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheeledState {
    /// Body displacement y_s [m] from static equilibrium.
    pub ys: f64,
    /// Body velocity ẏ_s [m/s].
    pub vs: f64,
    /// Wheel displacement y_u [m] from static equilibrium.
    pub yu: f64,
    /// Wheel velocity ẏ_u [m/s].
    pub vu: f64,
    /// Mode of the suspension element.
    pub mode: ContactMode,
    /// True while the wheel is in flight.
    pub flight: bool,
}

impl WheeledState {
    /// Both masses at rest at static equilibrium, on the road (the modes are reconciled with
    /// the road at the lap start).
    pub fn at_rest() -> Self {
        Self {
            ys: 0.0,
            vs: 0.0,
            yu: 0.0,
            vu: 0.0,
            mode: ContactMode::SlipNegative,
            flight: false,
        }
    }

    /// The state vector `(y_s, ẏ_s, y_u, ẏ_u)`.
    pub fn vector(&self) -> [f64; 4] {
        [self.ys, self.vs, self.yu, self.vu]
    }
}

/// What happened at an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// `w` reached zero and the element sticks.
    Stick,
    /// The element slips again (a stick release, or a slip reversal at `w = 0`).
    Slip,
    /// The total contact force reached zero: the wheel lifts off.
    LiftOff,
    /// The tyre meets the road again.
    Landing,
}

/// One event of a lap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    /// Time since the lap start [s].
    pub t: f64,
    /// What happened.
    pub kind: EventKind,
    /// Suspension mode after it.
    pub mode: ContactMode,
}

/// Counters and contact statistics of one lap.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheeledLapStats {
    /// Pieces propagated (one more per event).
    pub substeps: usize,
    /// Mode switches of either kind.
    pub events: usize,
    /// Stick entries.
    pub sticks: usize,
    /// Lift-offs (flights begun) within the lap.
    pub flights: usize,
    /// Time in contact with the road [s].
    pub contact_time: f64,
    /// Longest flight [s] (a flight through the lap's end counted with its continuation at the
    /// start, exact for a periodic lap).
    pub longest_flight: f64,
    /// Pieces whose sampled switching-function rate changed sign more than once (see the
    /// module's assumption; searched between every sign change).
    pub refined: usize,
    /// Pieces per half knot interval ([`ExactWheeledQuarterCar::subintervals`]).
    pub subintervals: usize,
}

/// The motion at one probe position (see [`ExactWheeledQuarterCar::steady_trace_lap`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheeledTracePoint {
    /// Wheel position x [m] on the ring.
    pub x: f64,
    /// Time since the lap start [s].
    pub t: f64,
    /// State `(y_s, ẏ_s, y_u, ẏ_u)` [m, m/s, m, m/s].
    pub z: [f64; 4],
    /// Total momentum `m_s ẏ_s + m_u ẏ_u` [kg m/s].
    pub momentum: f64,
    /// True while in flight.
    pub flight: bool,
}

/// The result of one lap.
#[derive(Debug, Clone, PartialEq)]
pub struct WheeledLap {
    /// Mean dynamic tyre force `F̄_t` [N] over cell `i = [x_i − Δx/2, x_i + Δx/2]`, N values
    /// (tension positive; the total contact force is `S − F̄_t`, zero in flight).
    pub loads: Vec<f64>,
    /// State at the lap start (after reconciling the modes with the road).
    pub start_state: WheeledState,
    /// State at the lap end.
    pub end_state: WheeledState,
    /// Counters and contact statistics.
    pub stats: WheeledLapStats,
    /// The events of the lap in time order (empty on laps of the steady iteration that are not
    /// returned).
    pub events: Vec<Event>,
    /// Time-weighted mean of `F_t` over the lap [N] (exact: `−Δp/T`).
    pub force_mean: f64,
    /// Lap duration T = N Δx / v [s].
    pub duration: f64,
    /// Jacobian `∂z_end/∂z_start` of the lap map.
    pub jacobian: [[f64; 4]; 4],
    /// Displacement scale [m]: max |y_s|, |y_u| at the midpoints plus max |u| at the knots.
    pub scale_y: f64,
    /// Velocity scale [m/s]: max |ẏ_s|, |ẏ_u| at the midpoints.
    pub scale_v: f64,
    /// Estimated rounding noise of the end state relative to the scales [-].
    pub round_off_floor: f64,
}

/// A lap driven in periodic steady state.
#[derive(Debug, Clone, PartialEq)]
pub struct WheeledSteadyLap {
    /// The periodic lap.
    pub lap: WheeledLap,
    /// Relative residual `max(|Δy|/Y, |Δv|/V)` between the lap's end and start states.
    pub residual: f64,
    /// Laps driven in total (including the returned one).
    pub laps: usize,
    /// Converged or stalled at the round-off floor.
    pub convergence: Convergence,
}

/// Suspension part of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Susp {
    /// Slip with `w > 0` (0) or `w < 0` (1).
    Slip(usize),
    Stick,
}

impl Susp {
    fn public(self) -> ContactMode {
        match self {
            Susp::Slip(0) => ContactMode::SlipPositive,
            Susp::Slip(_) => ContactMode::SlipNegative,
            Susp::Stick => ContactMode::Stick,
        }
    }
}

/// A mode: suspension part and flight flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Mode {
    susp: Susp,
    flight: bool,
}

impl Mode {
    /// Index into the mode table: `2 × (0 slip+, 1 slip−, 2 stick) + flight`.
    fn index(self) -> usize {
        let s = match self.susp {
            Susp::Slip(k) => k,
            Susp::Stick => 2,
        };
        2 * s + self.flight as usize
    }
}

/// An affine switching function `g = l·z + kq q(τ) + ku u(τ) + k0` of one mode, with its rate
/// `ġ = la·z + kq' q + kq q̇ + ku u̇ + k0'` (`la = Aᵀl`, `kq' = l·d`, `k0' = l·r`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Switch {
    l: Vector4<f64>,
    kq: f64,
    ku: f64,
    k0: f64,
    la: Vector4<f64>,
    kqd: f64,
    k0d: f64,
}

/// What a switching function's zero means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    /// `s·w` in slip: the element sticks or reverses.
    Reversal,
    /// `R ∓ f` in stick: the element slips again.
    Release,
    /// `N` in contact: lift-off.
    LiftOff,
    /// `−δ` or `−N` in flight: landing where all of these are negative.
    Landing,
}

/// One mode's constants: the system, its exact piece step, its switching functions.
#[derive(Debug, Clone)]
pub(crate) struct ModeData {
    a: Matrix4<f64>,
    d: Vector4<f64>,
    r: Vector4<f64>,
    /// `e^{AL}`.
    e: Matrix4<f64>,
    /// Responses over L to `d·s^j`, j = 0..3, and to `r`.
    t: [Vector4<f64>; 4],
    tr: Vector4<f64>,
    /// Switching functions that end this mode, with their roles.
    switches: Vec<(Role, Switch)>,
    /// Row abs sums of `e^{AL}` (position rows: position/velocity columns; velocity rows: the
    /// same) and abs of the responses (position, velocity), for the round-off floor.
    e_abs: [f64; 4],
    t_abs: [[f64; 2]; 5],
}

/// The road over one piece: `u(a + s)` and `q(a + s) = c_t u + d_t u̇` as monomials in `s`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PieceRoad {
    u: [f64; 4],
    q: [f64; 4],
    /// Time of `s = 0` since the lap start [s] and position [m].
    t0: f64,
    x0: f64,
}

/// The exact propagator of a wheeled quarter car at one speed and knot spacing.
#[derive(Debug, Clone)]
pub struct ExactWheeledQuarterCar {
    ms: f64,
    mu: f64,
    c: f64,
    ct: f64,
    dt: f64,
    friction: f64,
    static_load: f64,
    speed: f64,
    spacing: f64,
    half: f64,
    unilateral: bool,
    /// No w events (ζ = 0 and R = 0: both slip modes identical).
    smooth: bool,
    modes: Vec<ModeData>,
    sub: usize,
    sub_len: f64,
    rho: f64,
}
