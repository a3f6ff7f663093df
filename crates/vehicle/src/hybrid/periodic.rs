//! The periodic steady state of any piecewise-smooth system: period after period until the
//! start state repeats or its residual stalls at the round-off floor, refusing stiff work.

use super::{HybridError, positive};
use crate::steady::{Convergence, LapLimit, ResidualHistory};
use washboard_integrator::{IntegratorError, Options, PiecewiseSmooth, Start, Stats, integrate};

/// The most steps per period that the stability limit of the explicit methods may demand before
/// a steady-state search is refused as stiff ([`HybridError::Stiff`]): 1e5 steps per period,
/// over tens of periods per steady state and a hundred vehicles, is hours of work in which the
/// fastest mode, not the tolerance, sets every step (the cars of this project need 10²–10⁴).
pub const MAX_STEPS_PER_PERIOD: f64 = 1e5;

/// Settings of a periodic steady-state search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadySettings {
    /// Residual (∞-norm of the state change over one period relative to the state's ∞-norm)
    /// below which the state is periodic (default 1e-10).
    pub tol: f64,
    /// Periods driven at most before [`HybridError::NotPeriodic`] (default 2000).
    pub max_periods: usize,
    /// End a search early, with [`HybridError::NotPeriodic`], once its residuals show it will
    /// not converge within the periods left ([`LapLimit::give_up_early`]; default false: all
    /// `max_periods` are driven). Set where the caller has a fallback (`solver.passage =
    /// "auto"`).
    pub give_up_early: bool,
}

impl SteadySettings {
    /// The lap limit of a search under these settings (every path's searches take it).
    pub fn limit(&self) -> LapLimit {
        LapLimit {
            max_laps: self.max_periods,
            give_up_early: self.give_up_early,
        }
    }
}

impl Default for SteadySettings {
    fn default() -> Self {
        Self {
            tol: 1e-10,
            max_periods: 2000,
            give_up_early: false,
        }
    }
}

/// A periodic steady state: the start of a period that repeats.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyState<M, const N: usize> {
    /// The state, mode and time at the start of the repeating period (warm start for more).
    pub start: Start<M, N>,
    /// Final residual (relative state change over the last period).
    pub residual: f64,
    /// Periods driven (run-in included).
    pub periods: usize,
    /// Integrator counters over all periods.
    pub stats: Stats,
    /// Whether the tolerance was met or the residual stalled at its round-off floor (then the
    /// caller records [`Convergence::warning`]).
    pub convergence: Convergence,
}

/// Drives periods of length `period` [s] from `start` until the state at a period start repeats
/// (residual ≤ `settings.tol` and the same mode), or until the residual has stalled at its
/// round-off floor (accepted as [`Convergence::Stalled`], see [`crate::steady`]).
///
/// The floor of the residual (the ∞-norm of the state change relative to the state's ∞-norm) is
/// estimated as `√(steps·(4ε)² + events·(δt·‖f‖/‖y‖)²)`: a few roundings of the state's size per
/// step, and per event the event-time bracket `δt` ([`Options::event_time_tol`]) times the rate of
/// change of the state.
///
/// Before any work, a system that reports its fastest rate ([`PiecewiseSmooth::fastest_rate`])
/// is refused as [`HybridError::Stiff`] when the stability limit of the explicit method alone
/// demands more than [`MAX_STEPS_PER_PERIOD`] steps per period; after the first period, as
/// [`HybridError::StiffSteps`] when it took more than that many steps and the fastest mode set
/// them (a fast, lightly damped ringing the integrator must resolve for accuracy).
///
/// # Errors
/// [`HybridError::NotPeriodic`] after `settings.max_periods` (or fewer periods where
/// `settings.give_up_early` and the residuals show none would do; saying why), stiffness, or a
/// failed integration.
pub fn periodic_steady_state<S, const N: usize>(
    sys: &S,
    start: Start<S::Mode, N>,
    period: f64,
    opts: &Options,
    settings: &SteadySettings,
) -> Result<SteadyState<S::Mode, N>, HybridError>
where
    S: PiecewiseSmooth<N> + ?Sized,
{
    positive("period", period)?;
    check_stiffness(sys, period, opts)?;
    let mut cur = start;
    let mut stats = Stats::default();
    let mut residual = f64::INFINITY;
    let mut history = ResidualHistory::new();
    let mut events = 0;
    for k in 1..=settings.max_periods {
        let sol = integrate(sys, cur, cur.t + period, opts, &mut ()).map_err(stiff_cure)?;
        if k == 1 {
            check_step_count(sys, cur.t, period, opts, &sol.stats)?;
        }
        stats += sol.stats;
        let scale = sol.y.amax().max(cur.y.amax()).max(f64::MIN_POSITIVE);
        residual = (sol.y - cur.y).amax() / scale;
        history.push(residual);
        let mode = sol.mode;
        let rate = sys.rhs(&mode, sol.t, &sol.y).amax();
        let eps4 = 4.0 * f64::EPSILON;
        let per_event = opts.event_time_tol * rate / scale;
        let floor = (sol.stats.steps as f64 * eps4 * eps4
            + sol.stats.events as f64 * per_event * per_event)
            .sqrt();
        events = sol.stats.events;
        let same_mode = cur.mode.is_none_or(|m| m == sol.mode);
        cur = sol.restart();
        let convergence = if residual <= settings.tol && same_mode {
            Some(Convergence::Converged)
        } else if same_mode && history.stalled_at_floor(floor) {
            Some(Convergence::Stalled {
                residual,
                floor,
                tolerance: settings.tol,
            })
        } else {
            None
        };
        if let Some(convergence) = convergence {
            return Ok(SteadyState {
                start: cur,
                residual,
                periods: k,
                stats,
                convergence,
            });
        }
        if history.gives_up(settings.limit(), settings.tol, floor) {
            break;
        }
    }
    Err(HybridError::NotPeriodic {
        laps: history.laps(),
        residual,
        tolerance: settings.tol,
        diagnosis: Box::new(history.diagnose(settings.tol)),
        history: history.recent(),
        events,
    })
}

/// [`HybridError::Stiff`] when the stability limit alone needs more than
/// [`MAX_STEPS_PER_PERIOD`] steps per period [s] of `sys` under `opts` (the test
/// [`periodic_steady_state`] makes before its first period; it reads the system's fastest rate,
/// the period and the method, nothing of the motion, so a caller can make it before any work).
pub fn check_stiffness<S, const N: usize>(
    sys: &S,
    period: f64,
    opts: &Options,
) -> Result<(), HybridError>
where
    S: PiecewiseSmooth<N> + ?Sized,
{
    if opts.fixed_step.is_some() {
        return Ok(());
    }
    if let Some(rate) = sys.fastest_rate() {
        let limit = opts.method.stability_limit();
        let min_steps = period * rate / limit;
        if min_steps > MAX_STEPS_PER_PERIOD {
            return Err(HybridError::Stiff {
                rate,
                limit,
                period,
                min_steps,
                budget: MAX_STEPS_PER_PERIOD,
            });
        }
    }
    Ok(())
}

/// [`HybridError::StiffSteps`] when a period took more than [`MAX_STEPS_PER_PERIOD`] steps that
/// the fastest mode set: mean step `h̄` with `h̄·|λ|` within the stability limit, and more than
/// 4 steps per breakpoint or event of the period (which would otherwise explain them).
pub(super) fn check_step_count<S, const N: usize>(
    sys: &S,
    t0: f64,
    period: f64,
    opts: &Options,
    stats: &Stats,
) -> Result<(), HybridError>
where
    S: PiecewiseSmooth<N> + ?Sized,
{
    let Some(rate) = sys.fastest_rate() else {
        return Ok(());
    };
    if opts.fixed_step.is_some() || (stats.steps as f64) <= MAX_STEPS_PER_PERIOD {
        return Ok(());
    }
    let h_mean = period / stats.steps as f64;
    let h_lambda = h_mean * rate;
    if h_lambda > opts.method.stability_limit() {
        return Ok(());
    }
    // breakpoints in the period (counted up to the step count: only "more than a quarter of
    // the steps" matters)
    let mut breakpoints = 0usize;
    let mut t = t0;
    while breakpoints * 4 <= stats.steps {
        match sys.next_breakpoint(t) {
            Some(b) if b > t && b < t0 + period => {
                breakpoints += 1;
                t = b;
            }
            _ => break,
        }
    }
    if stats.steps > 4 * (breakpoints + stats.events + 1) {
        return Err(HybridError::StiffSteps {
            rate,
            period,
            steps: stats.steps,
            h_mean,
            h_lambda,
            breakpoints,
            events: stats.events,
        });
    }
    Ok(())
}

/// The integrator's stiffness report with the cure named; other errors unchanged.
pub(super) fn stiff_cure(e: IntegratorError) -> HybridError {
    match e {
        IntegratorError::Stiff { .. } => HybridError::StiffIntegration { source: e },
        e => HybridError::Integrator(e),
    }
}
