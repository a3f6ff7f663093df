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
use crate::driver::{SteadyLapDriver, check_general, check_road};
use crate::error::PassageError;
use crate::lap::{Lap, LapStats, WheelContact, load_statistics, window_means, window_times};
use crate::warm::{WarmStart, steady_from_extrapolated};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::WheeledQuarterCar;
use washboard_vehicle::exact::RoadView;
use washboard_vehicle::exact2::{ExactWheeledQuarterCar, WheeledState};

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

impl SteadyLapDriver for ExactWheeledDriver {
    fn exact_subintervals(&self) -> Option<usize> {
        Some(self.propagator.subintervals())
    }

    fn steady_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
    ) -> Result<Lap, PassageError> {
        check_road(config, road)?;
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
                let Some(extrapolated) = w.general_start(config.speed) else {
                    return Err(PassageError::WarmStart("holds no state vector".into()));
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
        let (n, dx, w) = (config.samples, config.spacing, config.half_width());
        let patch = matches!(config.window, LoadWindow::Patch { .. });
        let positions: Vec<f64> = if patch {
            (0..n)
                .map(|i| i as f64 * dx - w)
                .chain((0..n).map(|i| i as f64 * dx + w))
                .collect()
        } else {
            Vec::new()
        };
        let (steady, trace) = steady_from_extrapolated(start, unextrapolated, |start| {
            self.propagator.steady_trace_lap(
                RoadView::from_spline(road),
                start,
                config.steady.tol,
                config.steady.max_periods,
                &positions,
            )
        })?;
        let lap = steady.lap;
        let (ms, mu) = (self.car.body.mass, self.car.wheel.mass);
        let loads = if patch {
            let p: Vec<f64> = trace.iter().map(|t| t.momentum).collect();
            let t_in = window_times(n, dx, config.speed, -w, 0.0);
            let t_out = window_times(n, dx, config.speed, w, 0.0);
            let (a, b) = (lap.start_state, lap.end_state);
            let change = ms * (b.vs - a.vs) + mu * (b.vu - a.vu);
            window_means(
                &t_in,
                &p[..n],
                &t_out,
                &p[n..],
                change,
                2.0 * w / config.speed,
                -1.0,
            )
        } else {
            lap.loads
        };
        let static_load = self.car.total_mass() * config.gravity;
        let (dynamic_load_coefficient, min_contact_force) =
            load_statistics(&[(&loads, static_load)]);
        let end = lap.end_state;
        Ok(Lap {
            contact: vec![WheelContact {
                flights: lap.stats.flights,
                contact_fraction: lap.stats.contact_time / lap.duration,
                longest_flight: lap.stats.longest_flight,
            }],
            stats: LapStats {
                laps: steady.laps,
                residual: steady.residual,
                steps: lap.stats.substeps,
                events: lap.stats.events,
                dynamic_load_coefficient,
                min_contact_force,
            },
            loads,
            warm: WarmStart::general_after(
                warm,
                config.speed,
                end.vector().to_vec(),
                vec![end.mode],
                vec![end.flight],
            ),
        })
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        vec![self.car.total_mass() * gravity]
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), String> {
        check_general(warm, 4, 1)
    }

    fn describe(&self, _config: &PassageConfig) -> &'static str {
        "exact per-knot-interval propagation (piecewise-linear two-mass quarter car)"
    }
}
