//! The general path's lap: the event-aware integrator to the periodic steady state (or through
//! the approach laps of a transient passage), then one lap sampled when each wheel is at every
//! sample's window edges.

use crate::config::PassageConfig;
use crate::error::PassageError;
use crate::lap::{LapRun, LapStats, window_means, window_times};
use nalgebra::SVector;
use washboard_integrator::{
    PiecewiseSmooth, Samples, Solution, Start, integrate, integrate_sampled,
};
use washboard_vehicle::hybrid::periodic_steady_state;

/// One recorded lap of the general integrator.
pub(crate) struct GeneralLap<M, const N: usize> {
    /// The start of the recorded lap (the periodic state, or the state after the approach).
    pub start: Start<M, N>,
    /// Laps driven, the recorded one included.
    pub laps: usize,
    /// Relative residual of the recorded lap (∞-norm of its state change over the state's).
    pub residual: f64,
    /// True for a periodic lap, false for a transient passage's.
    pub periodic: bool,
    /// The end of the recorded lap.
    pub solution: Solution<M, N>,
    /// Per window list, the state when the wheel is at each sample's window edge (sample order).
    pub samples: Samples<N>,
    /// Per window list, those times within the lap [s] (sample order).
    pub times: Vec<Vec<f64>>,
}

impl<M, const N: usize> GeneralLap<M, N> {
    /// The lap statistics with its load statistics.
    pub fn stats(&self, dynamic_load_coefficient: f64, min_contact_force: f64) -> LapStats {
        LapStats {
            laps: self.laps,
            residual: self.residual,
            steps: self.solution.stats.steps,
            events: self.solution.stats.events,
            dynamic_load_coefficient,
            min_contact_force,
        }
    }
}

impl<M, const N: usize> GeneralLap<M, N> {
    /// Window-mean forces [N] of the window lists `k` (start) and `k + 1` (stop) from the
    /// momentum-like `q(y)` (`scale · Δq / Δt`, see [`window_means`]; `change` is the lap's
    /// change of `q`, the window duration `2 w / v` of `config`).
    pub fn window_means(
        &self,
        k: usize,
        config: &PassageConfig,
        q: impl Fn(&SVector<f64, N>) -> f64,
        change: f64,
        scale: f64,
    ) -> Vec<f64> {
        let at = |k: usize| -> Vec<f64> { self.samples[k].iter().map(&q).collect() };
        window_means(
            &self.times[k],
            &at(k),
            &self.times[k + 1],
            &at(k + 1),
            change,
            2.0 * config.half_width() / config.speed,
            scale,
        )
    }

    /// The state for the next vehicle's warm start: the periodic start, or a transient lap's
    /// end (the state the next lap would start from).
    pub fn next_state(&self) -> &SVector<f64, N> {
        if self.periodic {
            &self.start.y
        } else {
            &self.solution.y
        }
    }
}

/// Drives `model` from `start` to its periodic steady state (`run` periodic) or through the
/// approach laps (`run` transient), then records one lap sampled whenever a wheel is at
/// `x_i + shift` for every sample i, for each `(shift, offset)` in `windows` (`offset`: the
/// wheel's position relative to X = v t).
pub(crate) fn general_lap<S, const N: usize>(
    model: &S,
    start: Start<S::Mode, N>,
    config: &PassageConfig,
    windows: &[(f64, f64)],
    run: LapRun<'_>,
) -> Result<GeneralLap<S::Mode, N>, PassageError>
where
    S: PiecewiseSmooth<N>,
    S::Mode: Copy + PartialEq,
{
    let (n, spacing) = (config.samples, config.spacing);
    let period = n as f64 * spacing / config.speed;
    // The periodic search's own residual, or none (a transient lap's is measured below).
    let (start, laps, steady_residual) = match run {
        LapRun::Periodic(_) => {
            let steady =
                periodic_steady_state(model, start, period, &config.options, &config.steady)?;
            (steady.start, steady.periods, Some(steady.residual))
        }
        LapRun::Transient { approach_laps } => (
            approach(model, start, period, config, approach_laps)?,
            approach_laps.saturating_add(1),
            None,
        ),
    };
    let t0 = start.t;
    let times: Vec<Vec<f64>> = windows
        .iter()
        .map(|&(shift, offset)| window_times(n, spacing, config.speed, shift, offset))
        .collect();
    // The sampler needs sorted lists: sort each wheel's crossings, sample, then un-sort.
    let orders: Vec<Vec<usize>> = times
        .iter()
        .map(|t| {
            let mut idx: Vec<usize> = (0..n).collect();
            idx.sort_by(|&a, &b| t[a].total_cmp(&t[b]));
            idx
        })
        .collect();
    let sorted: Vec<Vec<f64>> = times
        .iter()
        .zip(&orders)
        .map(|(t, o)| o.iter().map(|&i| t0 + t[i]).collect())
        .collect();
    let lists: Vec<&[f64]> = sorted.iter().map(Vec::as_slice).collect();
    let (solution, sampled) =
        integrate_sampled(model, start, t0 + period, &config.options, &lists)?;
    let mut samples: Samples<N> = Vec::with_capacity(windows.len());
    for (k, order) in orders.iter().enumerate() {
        let mut unsorted = vec![SVector::<f64, N>::zeros(); n];
        for (slot, &i) in order.iter().enumerate() {
            unsorted[i] = sampled[k][slot];
        }
        samples.push(unsorted);
    }
    // The same norm as the periodic search's residual.
    let residual = steady_residual.unwrap_or_else(|| {
        let scale = solution.y.amax().max(start.y.amax()).max(f64::MIN_POSITIVE);
        (solution.y - start.y).amax() / scale
    });
    Ok(GeneralLap {
        start,
        laps,
        residual,
        periodic: steady_residual.is_some(),
        solution,
        samples,
        times,
    })
}

/// The start of the recorded lap of a transient passage: `entry` driven `laps` laps of
/// `period` [s] in one integration (no stop at the lap boundaries; `entry` itself for 0).
fn approach<S, const N: usize>(
    model: &S,
    entry: Start<S::Mode, N>,
    period: f64,
    config: &PassageConfig,
    laps: usize,
) -> Result<Start<S::Mode, N>, PassageError>
where
    S: PiecewiseSmooth<N>,
    S::Mode: Copy + PartialEq,
{
    if laps == 0 {
        return Ok(entry);
    }
    let end = entry.t + laps as f64 * period;
    Ok(integrate(model, entry, end, &config.options, &mut ())?.restart())
}
