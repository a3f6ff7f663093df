//! The periodic steady lap under unilateral contact: lap iteration with Newton steps on the lap
//! map's fixed point (kept only while they reduce the residual), accepting a residual stalled at
//! its round-off floor (see [`crate::steady`]).

use super::super::{ExactError, ExactQuarterCar, LapWorkspace, Mode, RoadView};
use super::{ExactFlightQuarterCar, FlightLap, FlightState, SteadyFlightLap};
use crate::lap_iteration::{LapIteration, newton_2x2};
use crate::steady::LapLimit;

/// The residual after which the next lap (from a Newton step) is expected to be the last, and
/// so is probed. Newton's error here goes like `K r²` with `K` about 0.2 on fig7's flying
/// laps (residuals 7.2e-2 → 8.8e-4 → 1.4e-7 → 4e-13), so a residual of 2e-5 leads to about
/// 1e-10; a wrong guess costs one lap's probes (too low: a lap driven again; too high: a probed
/// lap that is not the last), never a result.
const LIKELY_LAST_RESIDUAL: f64 = 2e-5;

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
        max_laps: impl Into<LapLimit>,
        positions: &[f64],
    ) -> Result<SteadyFlightLap, ExactError> {
        let mut work = LapWorkspace::new();
        self.steady_lap_into(road, start, tol, max_laps, positions, &mut work)?;
        Ok(work.flight)
    }

    /// [`Self::steady_lap`] into `work`, reusing its storage (the probes made again only where
    /// the positions changed, the road's terms, the lap's loads and probes): the same lap bit
    /// for bit, and no allocation once the workspace has held a lap of this ring and this many
    /// positions. Returns the lap, which stays in `work` (unspecified after an error).
    pub fn steady_lap_into<'w>(
        &self,
        road: RoadView<'_>,
        start: FlightState,
        tol: f64,
        max_laps: impl Into<LapLimit>,
        positions: &[f64],
        work: &'w mut LapWorkspace,
    ) -> Result<&'w SteadyFlightLap, ExactError> {
        let mut iteration = LapIteration::new(tol, max_laps)?;
        self.car.check_spacing(road)?;
        let LapWorkspace {
            probes,
            table,
            flight: out,
            ..
        } = work;
        // The probes depend on the positions, the road's grid and the car only; the road's
        // terms are the same for every lap of the search.
        let probes = probes.probes(&self.car, road, positions)?;
        table.fill(&self.car, road);
        let table = &*table;
        let mut z = start;
        let (mut prev_residual, mut prev_end) = (f64::INFINITY, None);
        let (mut newton_ok, mut from_newton) = (true, false);
        for laps in 1..=iteration.max_laps() {
            // Probe only a lap that is likely the last (the probes change no state: a lap that
            // converged unprobed is driven once more from the same start, the same lap).
            let probe_now = prev_residual < LIKELY_LAST_RESIDUAL;
            let probe_list = if probe_now { probes } else { &[] };
            self.drive_into((road, table), z, probe_list, &mut out.lap)?;
            let lap = &out.lap;
            let residual = Self::residual(lap);
            let convergence = iteration.judge(residual, lap.round_off_floor, Some(lap.events));
            if let Some(convergence) = convergence {
                if !probe_now && !probes.is_empty() {
                    self.drive_into((road, table), z, probes, &mut out.lap)?;
                }
                out.residual = residual;
                out.laps = laps;
                out.convergence = convergence;
                return Ok(out);
            }
            // Under a limit that may give up early: the residuals say no periodic lap within
            // the laps left (see crate::residual_trend::will_not_converge).
            if iteration.gives_up() {
                break;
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
                Self::newton_start(road, self.car.speed, lap)
            } else {
                None
            };
            from_newton = newton.is_some();
            z = newton.unwrap_or(lap.end_state);
        }
        Err(iteration.not_periodic())
    }

    /// Relative residual between a lap's end and start (the glued exact path's norm).
    fn residual(lap: &FlightLap) -> f64 {
        let dy = (lap.end_state.y - lap.start_state.y).abs();
        let dv = (lap.end_state.ydot - lap.start_state.ydot).abs();
        ExactQuarterCar::relative(dy, lap.scale_y)
            .max(ExactQuarterCar::relative(dv, lap.scale_ydot))
    }

    /// The Newton estimate `z + (I − J)⁻¹ (P(z) − z)` of the lap map's fixed point
    /// ([`newton_2x2`]), with the end's contact and a slip mode of the sign of its `w` (stick kept); `None` where `I − J`
    /// is singular or the estimate is not finite.
    fn newton_start(road: RoadView<'_>, speed: f64, lap: &FlightLap) -> Option<FlightState> {
        let (a, b) = (lap.start_state, lap.end_state);
        let (y, ydot) = newton_2x2(lap.jacobian, (a.y, a.ydot), (b.y, b.ydot))?;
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
