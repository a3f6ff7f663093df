//! What an integration hands out: smooth pieces to observers, samples, events, counters, its
//! start and end.

use crate::error::IntegratorError;
use crate::method::DenseStep;
use nalgebra::SVector;

/// Counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Accepted steps (a step cut short at an event counts once).
    pub steps: usize,
    /// Rejected step attempts.
    pub rejected: usize,
    /// Evaluations of the right-hand side.
    pub rhs_evals: usize,
    /// Events (located switching crossings).
    pub events: usize,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Self) {
        self.steps += o.steps;
        self.rejected += o.rejected;
        self.rhs_evals += o.rhs_evals;
        self.events += o.events;
    }
}

/// One located event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventRecord<M> {
    /// Crossing time [s].
    pub t: f64,
    /// Index of the switching function that crossed.
    pub index: usize,
    /// Mode before the event.
    pub from: M,
    /// Mode after the event.
    pub to: M,
}

/// A smooth piece of the solution handed to observers: the dense output of one step restricted
/// to `[t_start, t_end]`, all in one `mode`.
#[derive(Debug, Clone, Copy)]
pub struct Segment<'a, M, const N: usize> {
    /// Start of the piece [s].
    pub t_start: f64,
    /// End of the piece [s].
    pub t_end: f64,
    /// The mode throughout the piece.
    pub mode: &'a M,
    pub(crate) dense: &'a DenseStep<N>,
}

impl<M, const N: usize> Segment<'_, M, N> {
    /// State at `t ∈ [t_start, t_end]` from the step's interpolant.
    #[inline]
    pub fn eval(&self, t: f64) -> SVector<f64, N> {
        self.dense.eval(t)
    }
}

/// Receives every smooth piece of the solution, in time order, without gaps.
pub trait Observer<M, const N: usize> {
    /// Called once per piece.
    fn segment(&mut self, seg: &Segment<'_, M, N>);
}

impl<M, const N: usize> Observer<M, N> for () {
    fn segment(&mut self, _seg: &Segment<'_, M, N>) {}
}

/// Samples the solution at several sorted lists of times, from the interpolant (steps are not
/// shortened for them). Times must lie in the integration interval.
#[derive(Debug, Clone)]
pub struct Sampler<'a, const N: usize> {
    lists: Vec<&'a [f64]>,
    next: Vec<usize>,
    /// The sampled states, one vector per list, in the lists' order.
    pub values: Vec<Vec<SVector<f64, N>>>,
}

impl<'a, const N: usize> Sampler<'a, N> {
    /// A sampler for the given lists of times [s]; each list must be sorted ascending.
    pub fn new(lists: &[&'a [f64]]) -> Result<Self, IntegratorError> {
        for l in lists {
            for w in l.windows(2) {
                if w[1].total_cmp(&w[0]).is_lt() || w[1].is_nan() {
                    return Err(IntegratorError::InvalidInput {
                        what: "sample times must be sorted ascending",
                        value: w[1],
                    });
                }
            }
            if let Some(x) = l.iter().find(|x| !x.is_finite()) {
                return Err(IntegratorError::InvalidInput {
                    what: "sample time not finite",
                    value: *x,
                });
            }
        }
        Ok(Self {
            lists: lists.to_vec(),
            next: vec![0; lists.len()],
            values: lists.iter().map(|l| Vec::with_capacity(l.len())).collect(),
        })
    }

    pub(crate) fn check_range(&self, t0: f64, t1: f64) -> Result<(), IntegratorError> {
        for l in &self.lists {
            if let (Some(a), Some(b)) = (l.first(), l.last())
                && (*a < t0 || *b > t1)
            {
                let value = if *a < t0 { *a } else { *b };
                return Err(IntegratorError::InvalidInput {
                    what: "sample time outside the integration interval",
                    value,
                });
            }
        }
        Ok(())
    }

    /// True when every requested time has been sampled.
    pub fn is_complete(&self) -> bool {
        self.next
            .iter()
            .zip(&self.lists)
            .all(|(n, l)| *n == l.len())
    }
}

impl<M, const N: usize> Observer<M, N> for Sampler<'_, N> {
    fn segment(&mut self, seg: &Segment<'_, M, N>) {
        for (k, l) in self.lists.iter().enumerate() {
            while self.next[k] < l.len() && l[self.next[k]] <= seg.t_end {
                self.values[k].push(seg.eval(l[self.next[k]]));
                self.next[k] += 1;
            }
        }
    }
}

/// Two observers at once.
impl<M, const N: usize, A: Observer<M, N>, B: Observer<M, N>> Observer<M, N> for (A, B) {
    fn segment(&mut self, seg: &Segment<'_, M, N>) {
        self.0.segment(seg);
        self.1.segment(seg);
    }
}

/// Where an integration starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start<M, const N: usize> {
    /// Start time [s].
    pub t: f64,
    /// Start state.
    pub y: SVector<f64, N>,
    /// Start mode; `None`: [`PiecewiseSmooth::initial_mode`](crate::PiecewiseSmooth::initial_mode) decides.
    pub mode: Option<M>,
    /// Step size to try first [s] (e.g. the last one of a previous run); `None`: automatic.
    pub step: Option<f64>,
}

impl<M, const N: usize> Start<M, N> {
    /// Start at `(t, y)`, the system choosing the mode.
    pub fn new(t: f64, y: SVector<f64, N>) -> Self {
        Self {
            t,
            y,
            mode: None,
            step: None,
        }
    }
}

/// The end of an integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution<M, const N: usize> {
    /// End time [s] (the requested one).
    pub t: f64,
    /// End state.
    pub y: SVector<f64, N>,
    /// End mode.
    pub mode: M,
    /// Step size the controller proposes next [s] (warm restarts).
    pub next_step: f64,
    /// Counters.
    pub stats: Stats,
    /// Every located event, in time order.
    pub events: Vec<EventRecord<M>>,
}

impl<M: Copy, const N: usize> Solution<M, N> {
    /// A start at this solution's end (time, state, mode and step size).
    pub fn restart(&self) -> Start<M, N> {
        Start {
            t: self.t,
            y: self.y,
            mode: Some(self.mode),
            step: Some(self.next_step),
        }
    }
}
