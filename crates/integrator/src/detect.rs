//! Event detection within an accepted step: the switching functions checked at interior points
//! of the dense output and at the step end, each crossing located (Illinois), the earliest one
//! and those that crossed with it; and the Zeno guard over the recent event times.

use crate::error::IntegratorError;
use crate::method::DenseStep;
use crate::options::Options;
use crate::roots::illinois;
use crate::system::PiecewiseSmooth;
use nalgebra::SVector;
use std::collections::VecDeque;

/// A located crossing of one switching function within a step.
#[derive(Debug, Clone, Copy)]
struct Crossing {
    /// Final root bracket [s]: the function has its pre-crossing sign at `left` (or is zero)
    /// and its post-crossing sign (or zero) at `right`.
    left: f64,
    right: f64,
    /// The pre-crossing value the bracket started from.
    before: f64,
    /// Index of the switching function.
    index: usize,
}

/// The switching functions' values and the crossings of the current step (storage reused
/// from step to step).
pub(crate) struct Switching {
    /// The values at the current time (the start of the next step).
    pub(crate) g_prev: Vec<f64>,
    /// The values at the start of the check interval.
    g_a: Vec<f64>,
    /// The values at the end of the check interval (after a step without an event: its end).
    g_b: Vec<f64>,
    crossings: Vec<Crossing>,
    simultaneous: Vec<usize>,
}

/// One accepted step as the event detection sees it: from `t` [s] by `h` [s] to `t_new` [s]
/// (a breakpoint or the end where the step was cut there), its end state and dense output.
pub(crate) struct StepView<'d, const N: usize> {
    pub(crate) t: f64,
    pub(crate) h: f64,
    pub(crate) t_new: f64,
    pub(crate) y_new: SVector<f64, N>,
    pub(crate) dense: &'d DenseStep<N>,
}

impl Switching {
    /// Storage for `ng` switching functions.
    pub(crate) fn new(ng: usize) -> Self {
        Self {
            g_prev: vec![0.0; ng],
            g_a: vec![0.0; ng],
            g_b: vec![0.0; ng],
            crossings: Vec::with_capacity(ng),
            simultaneous: Vec::with_capacity(ng),
        }
    }

    /// Event detection on `[t, t_new]` at [`Options::interior_checks`] interior points and the
    /// end: every switching function that crosses in its direction in the first check interval
    /// with a crossing is located; returns the earliest root `(time [s], index)` (the first
    /// index among equal ones), `None` without a crossing. Errors where a switching function is
    /// not finite.
    pub(crate) fn detect<S, const N: usize>(
        &mut self,
        sys: &S,
        mode: &S::Mode,
        step: &StepView<'_, N>,
        opts: &Options,
    ) -> Result<Option<(f64, usize)>, IntegratorError>
    where
        S: PiecewiseSmooth<N> + ?Sized,
    {
        self.crossings.clear();
        let ng = self.g_prev.len();
        if ng == 0 {
            return Ok(None);
        }
        let nchk = opts.interior_checks + 1;
        self.g_a.copy_from_slice(&self.g_prev);
        let mut ta = step.t;
        for j in 1..=nchk {
            let tb = if j == nchk {
                step.t_new
            } else {
                step.t + step.h * (j as f64) / (nchk as f64)
            };
            let yb = if j == nchk {
                step.y_new
            } else {
                step.dense.eval(tb)
            };
            sys.switching(mode, tb, &yb, &mut self.g_b);
            for i in 0..ng {
                if !self.g_b[i].is_finite() {
                    return Err(IntegratorError::NonFiniteState { t: tb });
                }
                if sys.direction(mode, i).crossed(self.g_a[i], self.g_b[i]) {
                    let ends = ((ta, self.g_a[i]), (tb, self.g_b[i]));
                    if let Some(c) = locate(sys, mode, step.dense, i, ends, opts.event_time_tol) {
                        self.crossings.push(c);
                    }
                }
            }
            if !self.crossings.is_empty() {
                break;
            }
            self.g_a.copy_from_slice(&self.g_b);
            ta = tb;
        }
        Ok(earliest(&self.crossings))
    }

    /// The switching functions that crossed with the earliest one (`first`, at `te` [s] with
    /// state `ye`): overlapping root brackets, or already on the post-crossing side (or at
    /// zero) at `te`; sorted by index.
    pub(crate) fn simultaneous<S, const N: usize>(
        &mut self,
        sys: &S,
        mode: &S::Mode,
        te: f64,
        ye: &SVector<f64, N>,
        first: usize,
    ) -> &[usize]
    where
        S: PiecewiseSmooth<N> + ?Sized,
    {
        self.simultaneous.clear();
        if self.crossings.len() > 1 {
            sys.switching(mode, te, ye, &mut self.g_b);
            for c in &self.crossings {
                if c.index == first
                    || c.left <= te
                    || sys
                        .direction(mode, c.index)
                        .crossed(c.before, self.g_b[c.index])
                {
                    self.simultaneous.push(c.index);
                }
            }
            self.simultaneous.sort_unstable();
        } else {
            self.simultaneous.push(first);
        }
        &self.simultaneous
    }

    /// After a step without an event: the values at its end become the current ones.
    pub(crate) fn advance(&mut self) {
        self.g_prev.copy_from_slice(&self.g_b);
    }
}

/// The root bracket of switching function `i`, which crosses in its direction between
/// `(ta, g(ta))` and `(tb, g(tb))` on `dense`, to `tol` [s] (Illinois); `None` where it starts
/// at an exact zero (right after a restart on this surface) and only leaves zero towards the
/// post-crossing side: that crossing was the one just handled.
fn locate<S, const N: usize>(
    sys: &S,
    mode: &S::Mode,
    dense: &DenseStep<N>,
    i: usize,
    ((ta, g_ta), (tb, g_tb)): ((f64, f64), (f64, f64)),
    tol: f64,
) -> Option<Crossing>
where
    S: PiecewiseSmooth<N> + ?Sized,
{
    let ng = sys.num_switching();
    let mut gi = |tt: f64| {
        let mut buf = [0.0; 16];
        let yy = dense.eval(tt);
        if ng <= 16 {
            sys.switching(mode, tt, &yy, &mut buf[..ng]);
            buf[i]
        } else {
            let mut v = vec![0.0; ng];
            sys.switching(mode, tt, &yy, &mut v);
            v[i]
        }
    };
    let dir = sys.direction(mode, i);
    let (mut a, mut ga) = (ta, g_ta);
    if ga == 0.0 {
        // exact zero at the start: look for the pre-crossing sign closer and closer to ta, so
        // a later crossing in the same interval is not mistaken for ta itself
        let pre = (1..=60)
            .map(|k| ta + (tb - ta) * 0.5f64.powi(k))
            .map(|s| (s, gi(s)))
            .find(|&(_, gs)| gs != 0.0 && dir.crossed(gs, g_tb) && !dir.crossed(0.0, gs))?;
        (a, ga) = pre;
    }
    let (left, right) = illinois(&mut gi, a, tb, ga, g_tb, tol);
    Some(Crossing {
        left,
        right,
        before: ga,
        index: i,
    })
}

/// The earliest root `(right end of its bracket, index)` (the first index among equal ones).
fn earliest(crossings: &[Crossing]) -> Option<(f64, usize)> {
    crossings
        .iter()
        .fold(None, |best: Option<&Crossing>, c| match best {
            Some(b) if b.right <= c.right => Some(b),
            _ => Some(c),
        })
        .map(|c| (c.right, c.index))
}

/// The Zeno guard: the times of the last [`Options::zeno_events`] events; too many within
/// the window [s] is an error.
pub(crate) struct ZenoGuard {
    recent: VecDeque<f64>,
    events: usize,
    window: f64,
}

impl ZenoGuard {
    /// The guard of `events` events within `window` [s].
    pub(crate) fn new(events: usize, window: f64) -> Self {
        Self {
            recent: VecDeque::with_capacity(events),
            events,
            window,
        }
    }

    /// Records an event at `te` [s].
    pub(crate) fn record(&mut self, te: f64) {
        if self.recent.len() == self.events {
            self.recent.pop_front();
        }
        self.recent.push_back(te);
    }

    /// Errors where the recorded events up to `te` [s] fill the guard within its window.
    pub(crate) fn check(&self, te: f64) -> Result<(), IntegratorError> {
        if self.recent.len() == self.events
            && te - self.recent.front().copied().unwrap_or(te) <= self.window
        {
            return Err(IntegratorError::Zeno {
                t: te,
                events: self.events,
                window: self.window,
            });
        }
        Ok(())
    }
}
