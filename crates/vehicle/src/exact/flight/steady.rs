//! The periodic steady lap under unilateral contact: lap iteration with Newton steps on the lap
//! map's fixed point (kept only while they reduce the residual), accepting a residual stalled at
//! its round-off floor (see [`crate::steady`]).

use super::super::{ExactError, ExactQuarterCar, Mode, RoadView};
use super::{ExactFlightQuarterCar, FlightLap, FlightState, SteadyFlightLap};
use crate::steady::{Convergence, ResidualHistory};

impl ExactFlightQuarterCar {
    /// Drives laps from `start` until the lap-start state repeats to the relative tolerance
    /// `tol` (the residual of [`SteadyFlightLap`]), at most `max_laps` laps, and returns that
    /// lap, probed at `positions` [m] as [`Self::drive_lap`]. After each lap a Newton step on the
    /// lap map's fixed point is tried; a Newton lap whose residual grows sends the iteration back
    /// to the previous lap's end and stops Newton.
    ///
    /// Errors: `tol` not positive, `max_laps = 0`, [`ExactError::NotPeriodic`] after `max_laps`
    /// laps, and the errors of [`Self::drive_lap`].
    pub fn steady_lap(
        &self,
        road: RoadView<'_>,
        start: FlightState,
        tol: f64,
        max_laps: usize,
        positions: &[f64],
    ) -> Result<SteadyFlightLap, ExactError> {
        if !(tol.is_finite() && tol > 0.0) {
            return Err(ExactError::InvalidParameter {
                name: "tolerance",
                value: tol,
                requirement: "positive and finite",
            });
        }
        if max_laps == 0 {
            return Err(ExactError::InvalidParameter {
                name: "max_laps",
                value: 0.0,
                requirement: "at least 1",
            });
        }
        let mut z = start;
        let (mut prev_residual, mut prev_end) = (f64::INFINITY, None);
        let (mut newton_ok, mut from_newton) = (true, false);
        let mut history = ResidualHistory::new();
        let (mut residual, mut floor, mut events) = (f64::INFINITY, 0.0, 0);
        for laps in 1..=max_laps {
            let lap = self.drive_lap(road, z, positions)?;
            residual = Self::residual(&lap);
            history.push(residual);
            floor = lap.round_off_floor;
            events = lap.events;
            let convergence = if residual <= tol {
                Some(Convergence::Converged)
            } else if history.stalled_at_floor(floor) {
                Some(Convergence::Stalled {
                    residual,
                    floor,
                    tolerance: tol,
                })
            } else {
                None
            };
            if let Some(convergence) = convergence {
                return Ok(SteadyFlightLap {
                    lap,
                    residual,
                    laps,
                    convergence,
                });
            }
            if from_newton && residual > prev_residual {
                if let Some(end) = prev_end {
                    newton_ok = false;
                    from_newton = false;
                    z = end;
                    continue;
                }
            }
            prev_residual = residual;
            prev_end = Some(lap.end_state);
            let newton = if newton_ok {
                Self::newton_start(road, self.car.speed, &lap)
            } else {
                None
            };
            from_newton = newton.is_some();
            z = newton.unwrap_or(lap.end_state);
        }
        Err(ExactError::NotPeriodic {
            laps: max_laps,
            residual,
            tolerance: tol,
            diagnosis: history.diagnose(tol, floor),
            history: history.recent(),
            events,
        })
    }

    /// Relative residual between a lap's end and start (the glued exact path's norm).
    fn residual(lap: &FlightLap) -> f64 {
        let dy = (lap.end_state.y - lap.start_state.y).abs();
        let dv = (lap.end_state.ydot - lap.start_state.ydot).abs();
        ExactQuarterCar::relative(dy, lap.scale_y)
            .max(ExactQuarterCar::relative(dv, lap.scale_ydot))
    }

    /// The Newton estimate `z + (I − J)⁻¹ (P(z) − z)` of the lap map's fixed point, with the
    /// end's contact and a slip mode of the sign of its `w` (stick kept); `None` where `I − J`
    /// is singular or the estimate is not finite.
    fn newton_start(road: RoadView<'_>, speed: f64, lap: &FlightLap) -> Option<FlightState> {
        let j = lap.jacobian;
        let (a, b, c, d) = (1.0 - j[0][0], -j[0][1], -j[1][0], 1.0 - j[1][1]);
        let det = a * d - b * c;
        if !(det.is_finite() && det.abs() > 1e-14 * (a.abs() + b.abs()) * (c.abs() + d.abs())) {
            return None;
        }
        let r0 = lap.end_state.y - lap.start_state.y;
        let r1 = lap.end_state.ydot - lap.start_state.ydot;
        let y = lap.start_state.y + (d * r0 - b * r1) / det;
        let ydot = lap.start_state.ydot + (-c * r0 + a * r1) / det;
        if !(y.is_finite() && ydot.is_finite()) {
            return None;
        }
        let w = ydot - speed * road.coefficients()[0][1];
        let end = lap.end_state;
        let mode = if end.mode == Mode::Stick || end.flight {
            end.mode
        } else if w > 0.0 {
            Mode::SlipPositive
        } else if w < 0.0 {
            Mode::SlipNegative
        } else {
            end.mode
        };
        Some(FlightState {
            y,
            ydot,
            mode,
            flight: end.flight,
        })
    }
}
