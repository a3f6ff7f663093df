//! The event-aware driver: adaptive steps, event location on the dense output, restarts, output.

use crate::detect::{StepView, Switching, ZenoGuard};
use crate::error::IntegratorError;
use crate::method::{
    Attempt, DenseStep, Method, Stages, attempt_dop853, attempt_dopri5, dense_dop853, dense_dopri5,
};
use crate::options::{Options, STIFF_CHECKS};
use crate::output::{EventRecord, Observer, Segment, Solution, Start, Stats};
use crate::system::PiecewiseSmooth;
use nalgebra::SVector;

/// Step-size controller of Hairer's DOPRI5/DOP853 (PI control with `β`).
struct Controller {
    expo: f64,
    beta: f64,
    facc1: f64,
    facc2: f64,
    safe: f64,
    fac_old: f64,
    rejected: bool,
}

impl Controller {
    fn new(method: Method) -> Self {
        match method {
            // Hairer's DOPRI5 defaults: β = 0.04, fac1 = 0.2, fac2 = 10, safe = 0.9
            Method::Dopri5 => Self {
                expo: 0.2 - 0.04 * 0.75,
                beta: 0.04,
                facc1: 1.0 / 0.2,
                facc2: 1.0 / 10.0,
                safe: 0.9,
                fac_old: 1e-4,
                rejected: false,
            },
            // Hairer's DOP853 defaults: β = 0, fac1 = 0.333, fac2 = 6, safe = 0.9
            Method::Dop853 => Self {
                expo: 1.0 / 8.0,
                beta: 0.0,
                facc1: 1.0 / 0.333,
                facc2: 1.0 / 6.0,
                safe: 0.9,
                fac_old: 1e-4,
                rejected: false,
            },
        }
    }

    /// Accept or reject a step of size `h` with error `err`; returns (accepted, proposed h).
    fn control(&mut self, err: f64, h: f64) -> (bool, f64) {
        if !err.is_finite() {
            self.rejected = true;
            return (false, 0.2 * h);
        }
        let fac11 = err.powf(self.expo);
        let fac = (fac11 / self.fac_old.powf(self.beta) / self.safe).clamp(self.facc2, self.facc1);
        if err <= 1.0 {
            self.fac_old = err.max(1e-4);
            let mut h_new = h / fac;
            if self.rejected {
                h_new = h_new.min(h);
            }
            self.rejected = false;
            (true, h_new)
        } else {
            self.rejected = true;
            (false, h / self.facc1.min(fac11 / self.safe))
        }
    }
}

fn finite<const N: usize>(y: &SVector<f64, N>) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// Initial step size after Hairer & Wanner (Solving ODEs I, §II.4), for a method of order `p`.
fn initial_step<const N: usize, F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>>(
    f: &mut F,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    p: u32,
    opts: &Options,
    h_max: f64,
) -> f64 {
    let sc = |i: usize| opts.atol + opts.rtol * y[i].abs();
    let (mut d0, mut d1) = (0.0, 0.0);
    for i in 0..N {
        d0 += (y[i] / sc(i)).powi(2);
        d1 += (f0[i] / sc(i)).powi(2);
    }
    let (d0, d1) = ((d0 / N as f64).sqrt(), (d1 / N as f64).sqrt());
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(h_max);
    let y1 = y + f0 * h0;
    let f1 = f(t + h0, &y1);
    let mut d2 = 0.0;
    for i in 0..N {
        d2 += ((f1[i] - f0[i]) / sc(i)).powi(2);
    }
    let d2 = (d2 / N as f64).sqrt() / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / (p as f64 + 1.0))
    };
    (100.0 * h0).min(h1).min(h_max)
}

/// Integrates `sys` from `start` to `t_end`, handing every smooth piece to `observer`.
///
/// Never steps across a switching surface: after every accepted step the switching functions are
/// checked at the step end and at [`Options::interior_checks`] interior points of the dense
/// output; at a crossing in the function's direction the root is located on the dense output
/// (Illinois, bracket ≤ [`Options::event_time_tol`]), the step is cut there, the system chooses
/// the new mode and the integration restarts at the crossing with the last step size.
///
/// # Errors
/// [`IntegratorError`] on bad input, step-size underflow, an exhausted step budget, Zeno
/// behaviour, or a non-finite state.
pub fn integrate<S, O, const N: usize>(
    sys: &S,
    start: Start<S::Mode, N>,
    t_end: f64,
    opts: &Options,
    observer: &mut O,
) -> Result<Solution<S::Mode, N>, IntegratorError>
where
    S: PiecewiseSmooth<N> + ?Sized,
    O: Observer<S::Mode, N>,
{
    let span = checked_span(&start, t_end, opts)?;
    let step = start.step;
    let mut run = Run::new(sys, start, t_end, span, opts);
    if span == 0.0 {
        let dense = DenseStep::constant(run.t, run.y);
        run.segment(observer, run.t, &dense);
        return Ok(run.finish());
    }
    run.first_step(step);
    while run.t < t_end {
        run.step(observer)?;
    }
    Ok(run.finish())
}

/// The span `t_end − t_start` [s] of a valid call (checked options, finite times in order, a
/// finite start state).
fn checked_span<M, const N: usize>(
    start: &Start<M, N>,
    t_end: f64,
    opts: &Options,
) -> Result<f64, IntegratorError> {
    opts.validate()?;
    let t0 = start.t;
    if !(t0.is_finite() && t_end.is_finite()) || t_end < t0 {
        return Err(IntegratorError::InvalidInput {
            what: "need finite t_start ≤ t_end",
            value: t_end - t0,
        });
    }
    if !finite(&start.y) {
        return Err(IntegratorError::NonFiniteState { t: t0 });
    }
    Ok(t_end - t0)
}

/// How the next step ends: at the end of the integration, at a breakpoint of the vector field,
/// or where the step size takes it.
#[derive(Debug, Clone, Copy)]
struct StepPlan {
    /// The step ends at `t_end`.
    last: bool,
    /// The breakpoint [s] the step ends at.
    breakpoint: Option<f64>,
    /// The step size proposed before it was cut to the end or a breakpoint [s].
    h_proposed: f64,
}

/// One integration between its steps: the system, the settings, the current time, state, mode
/// and step size, the stages, the counters and the event bookkeeping.
struct Run<'a, S: PiecewiseSmooth<N> + ?Sized, const N: usize> {
    sys: &'a S,
    opts: &'a Options,
    t_end: f64,
    h_max: f64,
    t: f64,
    y: SVector<f64, N>,
    mode: S::Mode,
    h: f64,
    st: Stages<N>,
    controller: Controller,
    stats: Stats,
    events: Vec<EventRecord<S::Mode>>,
    switching: Switching,
    zeno: ZenoGuard,
    attempts: usize,
    /// Consecutive stiffness checks that fired, and calm ones since.
    stiff_count: usize,
    calm_count: usize,
}

impl<'a, S: PiecewiseSmooth<N> + ?Sized, const N: usize> Run<'a, S, N> {
    /// The run from `start` to `t_end` over `span = t_end − t_start` [s]: its mode (the start's
    /// or the system's choice) and the switching functions at the start.
    fn new(sys: &'a S, start: Start<S::Mode, N>, t_end: f64, span: f64, opts: &'a Options) -> Self {
        let h_max = opts
            .max_step
            .unwrap_or(span)
            .min(span)
            .max(f64::MIN_POSITIVE);
        let zeno_window = opts
            .zeno_window
            .unwrap_or(1e-6 * span.max(f64::MIN_POSITIVE));
        let mode = start
            .mode
            .unwrap_or_else(|| sys.initial_mode(start.t, &start.y));
        let mut switching = Switching::new(sys.num_switching());
        sys.switching(&mode, start.t, &start.y, &mut switching.g_prev);
        Self {
            sys,
            opts,
            t_end,
            h_max,
            t: start.t,
            y: start.y,
            mode,
            h: 0.0,
            st: Stages::new(),
            controller: Controller::new(opts.method),
            stats: Stats::default(),
            events: Vec::new(),
            switching,
            zeno: ZenoGuard::new(opts.zeno_events, zeno_window),
            attempts: 0,
            stiff_count: 0,
            calm_count: 0,
        }
    }

    /// The first right-hand side and step size: the fixed step, the start's `step` [s] where
    /// given (at most the largest step), else Hairer's initial guess.
    fn first_step(&mut self, step: Option<f64>) {
        let (sys, opts, mode) = (self.sys, self.opts, self.mode);
        self.st.k[0] = sys.rhs(&mode, self.t, &self.y);
        self.stats.rhs_evals += 1;
        self.h = match (opts.fixed_step, step) {
            (Some(h), _) => h,
            (None, Some(h)) if h > 0.0 && h.is_finite() => h.min(self.h_max),
            _ => {
                self.stats.rhs_evals += 1;
                initial_step(
                    &mut |t, y| sys.rhs(&mode, t, y),
                    self.t,
                    &self.y,
                    &self.st.k[0],
                    opts.method.order(),
                    opts,
                    self.h_max,
                )
            }
        };
    }

    /// One attempted step: accepted (with its events handled) or rejected (with a smaller
    /// step size).
    fn step<O: Observer<S::Mode, N>>(&mut self, observer: &mut O) -> Result<(), IntegratorError> {
        self.attempts += 1;
        if self.attempts > self.opts.max_steps {
            return Err(IntegratorError::TooManySteps {
                t: self.t,
                max_steps: self.opts.max_steps,
            });
        }
        let plan = self.plan()?;
        let att = self.attempt();
        let Some(h_new) = self.accept(&att)? else {
            return Ok(());
        };
        let t_new = match (plan.last, plan.breakpoint) {
            (true, _) => self.t_end,
            (false, Some(b)) => b,
            (false, None) => self.t + self.h,
        };
        let (dense, fsal) = self.dense(&att);
        self.stats.steps += 1;
        self.check_stiffness(&att.y_new, t_new)?;
        let view = StepView {
            t: self.t,
            h: self.h,
            t_new,
            y_new: att.y_new,
            dense: &dense,
        };
        match self
            .switching
            .detect(self.sys, &self.mode, &view, self.opts)?
        {
            None => {
                self.segment(observer, t_new, &dense);
                self.advance(t_new, att.y_new, fsal, &plan, h_new);
                Ok(())
            }
            Some((te, first)) => {
                let ye = dense.eval(te);
                self.segment(observer, te, &dense);
                self.restart_at_event(te, ye, first, h_new)
            }
        }
    }

    /// Cuts the step size to end the step at a breakpoint of the vector field ahead or at the
    /// end; errors where it underflows.
    fn plan(&mut self) -> Result<StepPlan, IntegratorError> {
        let (t, t_end) = (self.t, self.t_end);
        let mut plan = StepPlan {
            last: false,
            breakpoint: None,
            h_proposed: self.h,
        };
        if let Some(b) = self.sys.next_breakpoint(t)
            && b > t
            && b < t_end
            && t + 1.01 * self.h >= b
        {
            self.h = b - t;
            plan.breakpoint = Some(b);
        }
        if t + 1.01 * self.h >= t_end {
            self.h = t_end - t;
            plan.last = true;
            plan.breakpoint = None;
        }
        if self.h <= 10.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE) && !plan.last {
            return Err(IntegratorError::StepSizeUnderflow { t, h: self.h });
        }
        Ok(plan)
    }

    /// The attempt of the method from the current state with the current step size.
    fn attempt(&mut self) -> Attempt<N> {
        let (sys, mode, opts) = (self.sys, self.mode, self.opts);
        let mut f = |tt: f64, yy: &SVector<f64, N>| sys.rhs(&mode, tt, yy);
        let (t, h) = (self.t, self.h);
        let att = match opts.method {
            Method::Dopri5 => {
                attempt_dopri5(&mut f, &mut self.st, t, &self.y, h, opts.rtol, opts.atol)
            }
            Method::Dop853 => {
                attempt_dop853(&mut f, &mut self.st, t, &self.y, h, opts.rtol, opts.atol)
            }
        };
        self.stats.rhs_evals += att.evals;
        att
    }

    /// The controller's verdict on `att`: `Some(proposed step size [s])` where it is accepted;
    /// `None` where it is rejected (the step size reduced). Errors on a state that is not
    /// finite.
    fn accept(&mut self, att: &Attempt<N>) -> Result<Option<f64>, IntegratorError> {
        let fixed = self.opts.fixed_step;
        let (accepted, h_new) = match fixed {
            Some(h) => (finite(&att.y_new), h),
            None => self.controller.control(att.err, self.h),
        };
        if !accepted {
            if fixed.is_some() {
                return Err(IntegratorError::NonFiniteState { t: self.t + self.h });
            }
            self.stats.rejected += 1;
            self.h = h_new;
            return Ok(None);
        }
        if !finite(&att.y_new) {
            return Err(IntegratorError::NonFiniteState { t: self.t + self.h });
        }
        Ok(Some(h_new))
    }

    /// The dense output of the accepted step `att` and `f(t + h, y_new)` (the next step's first
    /// stage).
    fn dense(&mut self, att: &Attempt<N>) -> (DenseStep<N>, SVector<f64, N>) {
        let (sys, mode) = (self.sys, self.mode);
        let mut f = |tt: f64, yy: &SVector<f64, N>| sys.rhs(&mode, tt, yy);
        let (t, h) = (self.t, self.h);
        match self.opts.method {
            Method::Dopri5 => (dense_dopri5(&self.st, t, &self.y, h), self.st.k[6]),
            Method::Dop853 => {
                self.st.k[12] = f(t + h, &att.y_new);
                self.stats.rhs_evals += 4;
                let dense = dense_dop853(&mut f, &mut self.st, t, &self.y, &att.y_new, h);
                (dense, self.st.k[12])
            }
        }
    }

    /// Hairer's stiffness test (every `n` accepted steps, then every step while it fires):
    /// errors after [`STIFF_CHECKS`] consecutive checks above the method's stability limit.
    fn check_stiffness(
        &mut self,
        y_new: &SVector<f64, N>,
        t_new: f64,
    ) -> Result<(), IntegratorError> {
        let opts = self.opts;
        let Some(every) = opts.stiffness_check else {
            return Ok(());
        };
        if opts.fixed_step.is_some() || !(self.stats.steps % every == 0 || self.stiff_count > 0) {
            return Ok(());
        }
        let Some(hl) = self.st.h_lambda(opts.method, y_new, self.h) else {
            return Ok(());
        };
        if hl > opts.method.stability_limit() {
            self.calm_count = 0;
            self.stiff_count += 1;
            if self.stiff_count == STIFF_CHECKS {
                return Err(IntegratorError::Stiff {
                    t: t_new,
                    h: self.h,
                    h_lambda: hl,
                    checks: STIFF_CHECKS,
                });
            }
        } else {
            self.calm_count += 1;
            if self.calm_count == 6 {
                self.stiff_count = 0;
            }
        }
        Ok(())
    }

    /// Hands the smooth piece from the current time to `t_end` [s] of `dense` to `observer`.
    fn segment<O: Observer<S::Mode, N>>(&self, observer: &mut O, t_end: f64, dense: &DenseStep<N>) {
        observer.segment(&Segment {
            t_start: self.t,
            t_end,
            mode: &self.mode,
            dense,
        });
    }

    /// Moves to the end `t_new` [s] of a step without an event, with its state, next first
    /// stage and the next step size (a step shortened to reach a breakpoint keeps the
    /// controller's earlier proposal).
    fn advance(
        &mut self,
        t_new: f64,
        y_new: SVector<f64, N>,
        fsal: SVector<f64, N>,
        plan: &StepPlan,
        h_new: f64,
    ) {
        self.t = t_new;
        self.y = y_new;
        self.st.k[0] = fsal;
        self.switching.advance();
        self.h = if plan.breakpoint.is_some() {
            h_new.max(plan.h_proposed)
        } else {
            h_new
        }
        .min(self.h_max);
    }

    /// Restarts at the event at `te` [s] (state `ye`, earliest function `first`): the system
    /// chooses the new mode (and state) for every function that crossed there, the events are
    /// recorded (Zeno guard), and the integration goes on with the step the controller
    /// proposed (not longer than the cut step).
    fn restart_at_event(
        &mut self,
        te: f64,
        ye: SVector<f64, N>,
        first: usize,
        h_new: f64,
    ) -> Result<(), IntegratorError> {
        let (sys, mode) = (self.sys, self.mode);
        let simultaneous = self.switching.simultaneous(sys, &mode, te, &ye, first);
        let tr = if simultaneous.len() == 1 {
            sys.event(&mode, first, te, &ye)
        } else {
            sys.events(&mode, simultaneous, te, &ye)
        };
        for &index in simultaneous {
            self.stats.events += 1;
            self.events.push(EventRecord {
                t: te,
                index,
                from: mode,
                to: tr.mode,
            });
            self.zeno.record(te);
        }
        self.zeno.check(te)?;
        self.mode = tr.mode;
        self.y = tr.state.unwrap_or(ye);
        if !finite(&self.y) {
            return Err(IntegratorError::NonFiniteState { t: te });
        }
        self.t = te;
        self.st.k[0] = sys.rhs(&self.mode, self.t, &self.y);
        self.stats.rhs_evals += 1;
        sys.switching(&self.mode, self.t, &self.y, &mut self.switching.g_prev);
        if self.opts.fixed_step.is_none() {
            self.h = h_new.min(self.h_max);
        }
        Ok(())
    }

    /// The solution at the current time.
    fn finish(self) -> Solution<S::Mode, N> {
        Solution {
            t: self.t,
            y: self.y,
            mode: self.mode,
            next_step: self.h,
            stats: self.stats,
            events: self.events,
        }
    }
}
