//! The exact per-knot-interval driver of the piecewise-linear lumped quarter car
//! ([`ExactDriver`]): the periodic lap (lap iteration with Newton steps in the vehicle crate)
//! and the transient passage (the approach laps driven one after another from the entry
//! state), both recorded by one function.

use crate::config::{LoadWindow, PassageConfig};
use crate::driver::SteadyLapDriver;
use crate::error::{PassageError, WarmStartMismatch};
use crate::lap::{
    Lap, LapRequest, LapRun, LapStats, WheelContact, WindowTimes, load_statistics,
    probed_window_means_kept, window_edges,
};
use crate::transient::entry_height;
use crate::warm::{WarmStart, steady_from_extrapolated};
use crate::work::PassageWork;
use washboard_vehicle::QuarterCar;
use washboard_vehicle::exact::{self, ExactQuarterCar, RoadView, TracePoint};

/// Which lap [`ExactDriver::record`] records, with its counters.
#[derive(Debug, Clone, Copy)]
struct Recorded {
    /// Laps driven, the recorded one included.
    laps: usize,
    /// Its relative residual.
    residual: f64,
    /// True for a transient lap: the cell that wraps through the lap end gets the lap's change
    /// of momentum (see [`ExactDriver::record`]).
    transient: bool,
}

/// The exact per-knot-interval propagation of the piecewise-linear quarter car.
#[derive(Debug, Clone)]
pub struct ExactDriver {
    car: QuarterCar,
    propagator: ExactQuarterCar,
}

impl ExactDriver {
    /// The driver; errors where the exact path does not apply (cubic spring, bad parameters).
    pub fn new(car: &QuarterCar, config: &PassageConfig) -> Result<Self, PassageError> {
        config.validate()?;
        // The passage's load statistics come from the loads (`load_statistics`), so the lap's
        // own force integrals are not needed.
        let propagator =
            ExactQuarterCar::new(car, config.speed, config.spacing)?.without_force_statistics();
        Ok(Self {
            car: *car,
            propagator,
        })
    }
}

impl ExactDriver {
    /// Records `recorded` (a lap of the propagator, probed at [`window_edges`] into `trace`
    /// with a patch) into `lap`: the loads, the contact and the statistics (not the warm
    /// start). With a patch the loads are the window means of the probed `ẏ` (the lap's change
    /// added to the windows that wrap through the lap end); with point contact the
    /// propagator's cell means, and on a transient lap the cell of sample 0 (which wraps) also
    /// gets the lap's change `−m (ẏ(T) − ẏ(0)) / (Δx/v)`, so that it is the mean force over the
    /// two parts of its window within the lap, as [`crate::lap::window_means`] defines it (a
    /// periodic lap's change is below its tolerance and is left out, as before).
    fn record(
        &self,
        config: &PassageConfig,
        recorded: &exact::Lap,
        trace: &[TracePoint],
        buffers: (&mut Vec<f64>, &mut WindowTimes),
        counts: Recorded,
        lap: &mut Lap,
    ) {
        let dx = config.spacing;
        let change = recorded.end_state.ydot - recorded.start_state.ydot;
        if matches!(config.window, LoadWindow::Patch { .. }) {
            let probed = trace.iter().map(|p| p.ydot);
            let weights = (change, -self.car.mass);
            probed_window_means_kept(&mut lap.loads, config, probed, weights, buffers);
        } else {
            lap.loads.clear();
            lap.loads.extend_from_slice(&recorded.loads);
            if counts.transient {
                lap.loads[0] += -self.car.mass * change / (dx / config.speed);
            }
        }
        let static_load = self.car.mass * config.gravity;
        let (dynamic_load_coefficient, min_contact_force) =
            load_statistics(&[(&lap.loads, static_load)]);
        lap.contact.clear();
        lap.contact.push(WheelContact::ALWAYS);
        lap.stats = LapStats {
            laps: counts.laps,
            residual: counts.residual,
            steps: recorded.stats.substeps,
            events: recorded.stats.events,
            dynamic_load_coefficient,
            min_contact_force,
        };
    }
}

/// `d / s`, with 0/0 = 0 and d/0 = ∞ (the vehicle crate's relative residual).
pub(crate) fn relative(d: f64, s: f64) -> f64 {
    if s > 0.0 {
        d / s
    } else if d == 0.0 {
        0.0
    } else {
        f64::INFINITY
    }
}

impl ExactDriver {
    /// The periodic lap of `request` from `warm` into `lap` (see [`SteadyLapDriver::lap_into`]).
    fn periodic_into(
        &self,
        request: LapRequest<'_>,
        warm: Option<&WarmStart>,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        let (config, road, work) = (request.config, request.road, request.work);
        // A warm start with a recorded drift at this speed starts extrapolated (see
        // `WarmStart::exact_start`): on a road that changes steadily between vehicles the first
        // lap then lands near enough to the periodic state for one Newton step to meet the
        // tolerance (two laps instead of three). Only the start changes: the returned lap still
        // met the tolerance, so the outputs move below it. `unextrapolated`: the periodic state
        // itself, where the start was extrapolated from it.
        let (start, unextrapolated) = match warm {
            Some(w @ WarmStart::Exact { y, ydot, mode, .. }) => {
                let (ys, vs, _) = w.exact_start(config.speed).unwrap_or((*y, *ydot, *mode));
                let plain = exact::State {
                    y: *y,
                    ydot: *ydot,
                    mode: *mode,
                };
                (
                    exact::State {
                        y: ys,
                        ydot: vs,
                        mode: *mode,
                    },
                    ((ys, vs) != (*y, *ydot)).then_some(plain),
                )
            }
            Some(w) => return Err(PassageError::WarmStart(self.accepts(w).unwrap_err())),
            None => (exact::State::at_rest(0.0), None),
        };
        let PassageWork {
            exact: lap_work,
            positions,
            ydot,
            window_times,
            ..
        } = work;
        // With a patch: ẏ where the patch starts and stops covering each sample, probed on the
        // periodic lap itself (only ẏ: the other fields of the trace are not read). Point
        // contact: the exact path's own cell means are the loads.
        let positions = window_edges(config, positions);
        steady_from_extrapolated(start, unextrapolated, |start| {
            self.propagator.steady_velocity_lap_into(
                RoadView::from_spline(road),
                start,
                config.steady.tol,
                config.steady.limit(),
                positions,
                lap_work,
            )
        })?;
        let steady = lap_work.steady();
        let recorded = Recorded {
            laps: steady.laps,
            residual: steady.residual,
            transient: false,
        };
        self.record(
            config,
            &steady.lap,
            lap_work.trace(),
            (ydot, window_times),
            recorded,
            lap,
        );
        let end = steady.lap.end_state;
        lap.warm = WarmStart::exact_after(warm, config.speed, (end.y, end.ydot, end.mode));
        Ok(())
    }

    /// The transient passage of `request` after `approach_laps` laps into `lap`.
    fn transient_into(
        &self,
        request: LapRequest<'_>,
        approach_laps: usize,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        let (config, road, work) = (request.config, request.road, request.work);
        let view = RoadView::from_spline(road);
        let mut start = exact::State::at_rest(entry_height(road));
        for _ in 0..approach_laps {
            start = self.propagator.drive_lap(view, start)?.end_state;
        }
        let positions = window_edges(config, &mut work.positions);
        let (recorded, trace) = if positions.is_empty() {
            (self.propagator.drive_lap(view, start)?, Vec::new())
        } else {
            self.propagator.trace_lap(view, start, positions)?
        };
        let (dy, dv) = (
            recorded.end_state.y - recorded.start_state.y,
            recorded.end_state.ydot - recorded.start_state.ydot,
        );
        let residual =
            relative(dy.abs(), recorded.scale_y).max(relative(dv.abs(), recorded.scale_ydot));
        let counts = Recorded {
            laps: approach_laps.saturating_add(1),
            residual,
            transient: true,
        };
        let buffers = (&mut work.ydot, &mut work.window_times);
        self.record(config, &recorded, &trace, buffers, counts, lap);
        let end = recorded.end_state;
        lap.warm = WarmStart::exact(end.y, end.ydot, end.mode);
        Ok(())
    }
}

impl SteadyLapDriver for ExactDriver {
    fn exact_subintervals(&self) -> Option<usize> {
        Some(self.propagator.subintervals())
    }

    fn lap_into(&self, request: LapRequest<'_>, lap: &mut Lap) -> Result<(), PassageError> {
        match request.run {
            LapRun::Periodic(warm) => self.periodic_into(request, warm, lap),
            LapRun::Transient { approach_laps } => self.transient_into(request, approach_laps, lap),
        }
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        vec![self.car.mass * gravity]
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), WarmStartMismatch> {
        match warm {
            WarmStart::Exact { .. } if warm.is_finite() => Ok(()),
            WarmStart::Exact { .. } => Err(WarmStartMismatch::NotFinite),
            WarmStart::General { .. } => Err(WarmStartMismatch::GeneralPath),
        }
    }

    fn describe(&self, _config: &PassageConfig) -> &'static str {
        "exact per-knot-interval propagation (piecewise-linear quarter car)"
    }
}
