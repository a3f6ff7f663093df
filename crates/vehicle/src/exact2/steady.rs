//! The periodic steady lap of the wheeled quarter car: lap iteration with Newton steps on the
//! 4-state lap map's fixed point, accepting a residual stalled at its round-off floor (as
//! [`crate::exact`]).

use super::lap::Probe;
use super::{
    ExactError, ExactWheeledQuarterCar, RoadView, WheeledLap, WheeledState, WheeledSteadyLap,
    WheeledTracePoint,
};
use crate::ContactMode;
use crate::lap_iteration::LapIteration;
use crate::steady::LapLimit;
use nalgebra::{Matrix4, Vector4};

/// Newton steps that increased the residual after which the plain lap iteration takes over.
pub const MAX_NEWTON_FAILURES: usize = 8;

impl ExactWheeledQuarterCar {
    /// Drives laps from `start` until the lap-start state repeats to the relative tolerance
    /// `tol` (see [`WheeledSteadyLap::residual`]), at most `max_laps` laps; a Newton step on
    /// the lap map's fixed point is tried after each lap (kept while it reduces the residual).
    ///
    /// Errors: `tol` not positive, `max_laps = 0`, [`ExactError::NotPeriodic`], and the
    /// errors of [`Self::drive_lap`].
    pub fn steady_lap(
        &self,
        road: RoadView<'_>,
        start: WheeledState,
        tol: f64,
        max_laps: impl Into<LapLimit>,
    ) -> Result<WheeledSteadyLap, ExactError> {
        Ok(self.steady(road, start, tol, max_laps, None)?.0)
    }

    /// Like [`Self::steady_lap`], and also returns the motion of the periodic lap at the wheel
    /// positions `positions` [m] (any order, wrapped onto the ring), in their order.
    pub fn steady_trace_lap(
        &self,
        road: RoadView<'_>,
        start: WheeledState,
        tol: f64,
        max_laps: impl Into<LapLimit>,
        positions: &[f64],
    ) -> Result<(WheeledSteadyLap, Vec<WheeledTracePoint>), ExactError> {
        let probes = self.probes(road, positions)?;
        self.steady(road, start, tol, max_laps, Some(&probes))
    }

    fn steady(
        &self,
        road: RoadView<'_>,
        start: WheeledState,
        tol: f64,
        max_laps: impl Into<LapLimit>,
        probes: Option<&[Probe]>,
    ) -> Result<(WheeledSteadyLap, Vec<WheeledTracePoint>), ExactError> {
        let mut iteration = LapIteration::new(tol, max_laps)?;
        let mut z = start;
        let mut prev_residual = f64::INFINITY;
        let mut prev_end: Option<WheeledState> = None;
        // Newton steps that made things worse; after each a plain lap, then Newton again (the
        // mode sequence of a lap with flights can change between laps, so one bad step says
        // little about the next), up to MAX_NEWTON_FAILURES.
        let mut failures = 0usize;
        let mut newton_next = true;
        for laps in 1..=iteration.max_laps() {
            // Probe (and keep the loads, counters and event log of) only a lap that is likely
            // the last: after a residual below 1e-4 (Newton converges quadratically), or after
            // a Newton step on an affine lap map (no switches and no flights: exact in one
            // step). A lap that converged without them is driven once more from the same start
            // (the same lap: they change no state), so the result is the same either way.
            let affine_next = self.smooth && !self.unilateral && laps > 1 && newton_next;
            let full = prev_residual < 1e-4 || affine_next;
            let probe_now = probes.filter(|_| full);
            let mut found = Self::blank_trace(probe_now.map_or(0, <[_]>::len));
            let list = probe_now.unwrap_or(&[]);
            let lap = if full {
                self.drive::<true>(road, z, &mut found, list)?
            } else {
                self.drive::<false>(road, z, &mut found, list)?
            };
            let residual = Self::residual(&lap);
            let events = full.then_some(lap.stats.events);
            let convergence = iteration.judge(residual, lap.round_off_floor, events);
            if let Some(convergence) = convergence {
                let (lap, found) = if full {
                    (lap, found)
                } else {
                    let p = probes.unwrap_or(&[]);
                    let mut found = Self::blank_trace(p.len());
                    (self.drive::<true>(road, z, &mut found, p)?, found)
                };
                return Ok((
                    WheeledSteadyLap {
                        lap,
                        residual,
                        laps,
                        convergence,
                    },
                    found,
                ));
            }
            // Under a limit that may give up early: the residuals say no periodic lap within
            // the laps left (see crate::residual_trend::will_not_converge).
            if iteration.gives_up() {
                break;
            }
            // A Newton step that made things worse: go back to the previous lap's end state (a
            // plain iteration).
            if residual > prev_residual
                && let Some(end) = prev_end.take()
            {
                failures += 1;
                newton_next = false;
                z = end;
                continue;
            }
            prev_residual = residual;
            prev_end = Some(lap.end_state);
            let newton = newton_next && failures < MAX_NEWTON_FAILURES;
            newton_next = true;
            z = if newton {
                Self::newton_start(&lap)
            } else {
                None
            }
            .unwrap_or(lap.end_state);
        }
        Err(iteration.not_periodic())
    }

    /// Relative residual `max(|Δy|/Y, |Δv|/V)` between a lap's end and start (modes not
    /// compared: at `w = 0` stick and slip starts are the same state).
    pub(crate) fn residual(lap: &WheeledLap) -> f64 {
        let (a, b) = (lap.start_state.vector(), lap.end_state.vector());
        let dy = (b[0] - a[0]).abs().max((b[2] - a[2]).abs());
        let dv = (b[1] - a[1]).abs().max((b[3] - a[3]).abs());
        Self::relative(dy, lap.scale_y).max(Self::relative(dv, lap.scale_v))
    }

    /// The Newton estimate `z + (I − J)⁻¹ (P(z) − z)` of the lap map's fixed point, with the
    /// end state's modes.
    fn newton_start(lap: &WheeledLap) -> Option<WheeledState> {
        let j = Matrix4::from_fn(|r, c| lap.jacobian[r][c]);
        let m = Matrix4::identity() - j;
        let a = Vector4::from(lap.start_state.vector());
        let b = Vector4::from(lap.end_state.vector());
        let dz = m.lu().solve(&(b - a))?;
        let z = a + dz;
        if !z.iter().all(|v| v.is_finite()) {
            return None;
        }
        let end = lap.end_state;
        let w = z[1] - z[3];
        let mode = if end.mode == ContactMode::Stick {
            ContactMode::Stick
        } else if w > 0.0 {
            ContactMode::SlipPositive
        } else if w < 0.0 {
            ContactMode::SlipNegative
        } else {
            end.mode
        };
        Some(WheeledState {
            ys: z[0],
            vs: z[1],
            yu: z[2],
            vu: z[3],
            mode,
            flight: end.flight,
        })
    }
}
