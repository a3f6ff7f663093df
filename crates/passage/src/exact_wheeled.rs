//! The exact per-knot-interval driver of the piecewise-linear two-mass quarter car
//! ([`ExactWheeledDriver`]) under either contact law.
//!
//! Loads are the window means of the dynamic tyre force from the total momentum
//! `m_s ẏ_s + m_u ẏ_u` (exact; a flight contributes `F_t = S`, a total contact force of zero);
//! with a contact patch the momentum is probed on the periodic lap where the patch starts and
//! stops covering each sample. The warm start is the general path's one-wheel form
//! (`state = (y_s, ẏ_s, y_u, ẏ_u)`, one suspension mode, one flight flag), so the two paths can
//! hand the periodic state to each other and checkpoints need no new format.

use crate::config::{LoadWindow, PassageConfig};
use crate::driver::{SteadyLapDriver, check_general};
use crate::error::{PassageError, WarmStartMismatch};
use crate::exact::relative;
use crate::lap::{
    Lap, LapRequest, LapRun, LapStats, WheelContact, load_statistics, probed_window_means_into,
    window_edges,
};
use crate::transient::entry_height;
use crate::warm::{Extrapolation, WarmStart, steady_from_extrapolated};
use washboard_vehicle::WheeledQuarterCar;
use washboard_vehicle::exact::RoadView;
use washboard_vehicle::exact2::{
    ExactWheeledQuarterCar, WheeledLap, WheeledState, WheeledTracePoint,
};

/// The exact propagation of the piecewise-linear two-mass quarter car (body, suspension with
/// bilinear damping and Coulomb friction, wheel, linear tyre; unilateral or bilateral contact).
#[derive(Debug, Clone)]
pub struct ExactWheeledDriver {
    car: WheeledQuarterCar,
    propagator: ExactWheeledQuarterCar,
}

impl ExactWheeledDriver {
    /// The driver; errors where the exact path does not apply (cubic spring, bad parameters,
    /// a static load ≤ 0 under unilateral contact).
    pub fn new(car: &WheeledQuarterCar, config: &PassageConfig) -> Result<Self, PassageError> {
        config.validate()?;
        let propagator = ExactWheeledQuarterCar::new(
            car,
            config.speed,
            config.spacing,
            config.gravity,
            config.contact,
        )?;
        Ok(Self {
            car: *car,
            propagator,
        })
    }

    /// The propagator.
    pub fn propagator(&self) -> &ExactWheeledQuarterCar {
        &self.propagator
    }
}

impl ExactWheeledDriver {
    /// The loads, contact and statistics of `recorded` (its `cell_loads`, or with a patch the
    /// window means of the momentum probed into `trace` at [`window_edges`], with `scratch`
    /// for [`probed_window_means_into`]), with
    /// `(laps, residual, transient)`: on a transient lap the cell of sample 0 (which wraps
    /// through the lap end) also gets the lap's change `−(p(T) − p(0)) / (Δx/v)`, the mean
    /// force over the two parts of its window within the lap as
    /// [`crate::lap::window_means`] defines it (a periodic lap's change is below its tolerance
    /// and is left out, as before).
    fn record(
        &self,
        config: &PassageConfig,
        mut cell_loads: Vec<f64>,
        recorded: &WheeledLap,
        trace: &[WheeledTracePoint],
        (laps, residual, transient): (usize, f64, bool),
        scratch: (&mut Vec<f64>, &mut Vec<f64>, &mut Vec<f64>),
    ) -> (Vec<f64>, Vec<WheelContact>, LapStats) {
        let dx = config.spacing;
        let (ms, mu) = (self.car.body.mass, self.car.wheel.mass);
        let (a, b) = (recorded.start_state, recorded.end_state);
        let change = ms * (b.vs - a.vs) + mu * (b.vu - a.vu);
        let loads = if matches!(config.window, LoadWindow::Patch { .. }) {
            let mut means = Vec::new();
            let probed = trace.iter().map(|t| t.momentum);
            probed_window_means_into(&mut means, config, probed, (change, -1.0), scratch);
            means
        } else {
            if transient {
                cell_loads[0] += -change / (dx / config.speed);
            }
            cell_loads
        };
        let static_load = self.car.total_mass() * config.gravity;
        let (dynamic_load_coefficient, min_contact_force) =
            load_statistics(&[(&loads, static_load)]);
        let contact = vec![WheelContact {
            flights: recorded.stats.flights,
            contact_fraction: recorded.stats.contact_time / recorded.duration,
            longest_flight: recorded.stats.longest_flight,
        }];
        let stats = LapStats {
            laps,
            residual,
            steps: recorded.stats.substeps,
            events: recorded.stats.events,
            dynamic_load_coefficient,
            min_contact_force,
        };
        (loads, contact, stats)
    }
}

/// The relative residual of a lap (the vehicle crate's norm): `max(|Δy|/Y, |Δv|/V)`.
fn residual(lap: &WheeledLap) -> f64 {
    let (a, b) = (lap.start_state.vector(), lap.end_state.vector());
    let dy = (b[0] - a[0]).abs().max((b[2] - a[2]).abs());
    let dv = (b[1] - a[1]).abs().max((b[3] - a[3]).abs());
    relative(dy, lap.scale_y).max(relative(dv, lap.scale_v))
}

impl ExactWheeledDriver {
    /// The periodic lap of `request` from `warm` into `lap` (see [`SteadyLapDriver::lap_into`]).
    fn periodic_into(
        &self,
        request: LapRequest<'_>,
        warm: Option<&WarmStart>,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        let (config, road, work) = (request.config, request.road, request.work);
        // `unextrapolated`: the warm start's periodic state itself, where the start was
        // extrapolated from it.
        let (start, unextrapolated) = match warm {
            None => (WheeledState::at_rest(), None),
            Some(w @ WarmStart::General { state, modes, .. }) => {
                self.accepts(w).map_err(PassageError::WarmStart)?;
                // Extrapolated by the recorded drift at this speed (see
                // `WarmStart::general_start`): on a road that changes steadily between
                // vehicles the first lap lands near the periodic state, so Newton needs a lap
                // less. Only the start changes; the returned lap still meets the tolerance.
                let Some(extrapolated) = w.general_start(config.speed, Extrapolation::Quadratic)
                else {
                    return Err(PassageError::WarmStart(WarmStartMismatch::NoStateVector));
                };
                let at = |z: &[f64]| WheeledState {
                    ys: z[0],
                    vs: z[1],
                    yu: z[2],
                    vu: z[3],
                    mode: modes[0],
                    flight: w.flies(0),
                };
                let plain = (extrapolated != *state).then(|| at(state));
                (at(&extrapolated), plain)
            }
            Some(w) => return Err(PassageError::WarmStart(self.accepts(w).unwrap_err())),
        };
        let positions = window_edges(config, &mut work.positions);
        let (mut steady, trace) = steady_from_extrapolated(start, unextrapolated, |start| {
            self.propagator.steady_trace_lap(
                RoadView::from_spline(road),
                start,
                config.steady.tol,
                config.steady.limit(),
                positions,
            )
        })?;
        let counts = (steady.laps, steady.residual, false);
        let cell_loads = std::mem::take(&mut steady.lap.loads);
        let scratch = (&mut work.ydot, &mut work.t_in, &mut work.t_out);
        let (loads, contact, stats) =
            self.record(config, cell_loads, &steady.lap, &trace, counts, scratch);
        let end = steady.lap.end_state;
        *lap = Lap {
            contact,
            stats,
            loads,
            warm: WarmStart::general_after(
                warm,
                config.speed,
                end.vector().to_vec(),
                vec![end.mode],
                vec![end.flight],
            ),
        };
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
        let u0 = entry_height(road);
        let mut start = WheeledState {
            ys: u0,
            yu: u0,
            ..WheeledState::at_rest()
        };
        for _ in 0..approach_laps {
            start = self.propagator.drive_lap(view, start)?.end_state;
        }
        let positions = window_edges(config, &mut work.positions);
        // The propagator probes a lap only within its steady search: one lap of it, with a
        // tolerance every residual meets, is the lap from `start` (driven twice there, once
        // unprobed: the one lap more than the cell window costs).
        let (mut recorded, trace) = if positions.is_empty() {
            (self.propagator.drive_lap(view, start)?, Vec::new())
        } else {
            let (one, trace) =
                self.propagator
                    .steady_trace_lap(view, start, f64::MAX, 1, positions)?;
            (one.lap, trace)
        };
        let counts = (approach_laps.saturating_add(1), residual(&recorded), true);
        let cell_loads = std::mem::take(&mut recorded.loads);
        let scratch = (&mut work.ydot, &mut work.t_in, &mut work.t_out);
        let (loads, contact, stats) =
            self.record(config, cell_loads, &recorded, &trace, counts, scratch);
        let end = recorded.end_state;
        *lap = Lap {
            contact,
            stats,
            loads,
            warm: WarmStart::general(end.vector().to_vec(), vec![end.mode], vec![end.flight]),
        };
        Ok(())
    }
}

impl SteadyLapDriver for ExactWheeledDriver {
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
        vec![self.car.total_mass() * gravity]
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), WarmStartMismatch> {
        check_general(warm, 4, 1)
    }

    fn describe(&self, _config: &PassageConfig) -> &'static str {
        "exact per-knot-interval propagation (piecewise-linear two-mass quarter car)"
    }
}
