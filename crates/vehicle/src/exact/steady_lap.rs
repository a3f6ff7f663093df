//! The periodic steady lap: lap iteration with Newton steps on the lap map's fixed point,
//! accepting a residual stalled at its round-off floor (see [`crate::steady`]).

use super::road_table::RoadTable;
use super::{ExactError, ExactQuarterCar, Lap, Mode, RoadView, State, SteadyLap, TracePoint};
use crate::lap_iteration::{LapIteration, newton_2x2};
use crate::steady::LapLimit;

/// The residual after which the next lap (from a Newton step) is expected to be the last, and
/// so is probed. Newton's error here goes like `K r²` with `K` about 1e-4 on the bilinear
/// cascade (`fig7-bilinear`: 1.2e-2 → 1.7e-8), so a residual of 1e-3 usually leads to one
/// below 1e-10; a wrong guess costs one lap's probes (too low: a lap driven again; too high: a
/// probed lap that is not the last), never a result.
pub(super) const LIKELY_LAST_RESIDUAL: f64 = 1e-3;

impl ExactQuarterCar {
    /// Drives laps from `start` until the lap-start state repeats to the relative tolerance
    /// `tol` (see [`SteadyLap::residual`]), at most `max_laps` laps, and returns that lap.
    /// After each lap a Newton step on the lap map's fixed point is tried (kept only while it
    /// reduces the residual).
    ///
    /// Errors: `tol` not positive, `max_laps = 0`, [`ExactError::NotPeriodic`] after `max_laps`
    /// laps, and the errors of [`Self::drive_lap`].
    pub fn steady_lap(
        &self,
        road: RoadView<'_>,
        start: State,
        tol: f64,
        max_laps: impl Into<LapLimit>,
    ) -> Result<SteadyLap, ExactError> {
        Ok(self.steady(road, start, tol, max_laps, None)?.0)
    }

    /// The steady-lap iteration of [`Self::steady_lap`], probing the periodic lap at `probes`
    /// and returning its trace (in the order of the probes' indices; empty without probes).
    pub(super) fn steady(
        &self,
        road: RoadView<'_>,
        start: State,
        tol: f64,
        max_laps: impl Into<LapLimit>,
        probes: Option<&[(usize, f64, usize)]>,
    ) -> Result<(SteadyLap, Vec<TracePoint>), ExactError> {
        let mut out = SteadyLap::blank();
        let mut trace = Vec::new();
        let mut table = RoadTable::default();
        self.steady_into::<false>(
            road,
            start,
            (tol, max_laps.into()),
            probes,
            (&mut trace, &mut table),
            &mut out,
        )?;
        Ok((out, trace))
    }

    /// [`Self::steady`] into `out` and `trace`, reusing their storage: every lap of the
    /// iteration is driven into `out.lap` (the iteration needs only the last lap's end state,
    /// Jacobian and scales), so nothing is allocated once they hold N loads and the probes.
    /// `(tol, max_laps)`: the residual tolerance and the lap limit, as for [`Self::steady`].
    /// `ONLY_YDOT`: the trace points get `ẏ`, position, time and mode only (see
    /// [`Self::drive_into`]).
    pub(super) fn steady_into<const ONLY_YDOT: bool>(
        &self,
        road: RoadView<'_>,
        start: State,
        (tol, max_laps): (f64, LapLimit),
        probes: Option<&[(usize, f64, usize)]>,
        (trace, table): (&mut Vec<TracePoint>, &mut RoadTable),
        out: &mut SteadyLap,
    ) -> Result<(), ExactError> {
        let mut iteration = LapIteration::new(tol, max_laps)?;
        // The road's terms, the same for every lap of the search.
        table.fill(self, road);
        let table = &*table;
        // The lap's range of road accelerations, made on first use (only a stuck lap end under
        // friction reads it).
        let mut accel = None;
        let mut z = start;
        let mut prev_residual = f64::INFINITY;
        let mut prev_end: Option<State> = None;
        let mut newton_ok = true;
        // Whether `z` is a Newton estimate (else the previous lap's end or the given start).
        let mut from_newton = false;
        for laps in 1..=iteration.max_laps() {
            // Probing costs about a lap's propagation again: probe only a lap that is likely the
            // last (Newton converges quadratically, so after a residual below
            // `LIKELY_LAST_RESIDUAL` it usually is); a lap that converged unprobed is driven once
            // more from the same start (the same lap: probes and loads change no state).
            // Without switches (ζ = 0, R = 0) the lap map is affine: the lap after a Newton step
            // is periodic to round-off, so it is probed too.
            let affine_next = self.smooth && laps > 1 && newton_ok;
            let probe_now = probes.filter(|_| prev_residual < LIKELY_LAST_RESIDUAL || affine_next);
            // Loads and force statistics are only needed from the returned lap. With probes only
            // a probed lap is returned (an unprobed one is driven again), so the others skip
            // them; without probes any lap may be the last.
            let full = probes.is_none() || probe_now.is_some();
            // A probed lap writes every probe's point; the others leave the trace alone (a
            // placeholder of the probes' length, or the last probed lap's points).
            match (probe_now, probes) {
                (Some(p), _) => Self::trace_room(trace, p.len()),
                (None, None) => trace.clear(),
                (None, Some(_)) => {}
            }
            let probe_list = probe_now.unwrap_or(&[]);
            let lap = &mut out.lap;
            if full {
                self.drive_into::<true, ONLY_YDOT>((road, table), z, trace, probe_list, lap)?;
            } else {
                self.drive_into::<false, ONLY_YDOT>((road, table), z, trace, probe_list, lap)?;
            }
            let residual = Self::residual(lap);
            // Met the tolerance, or stalled at the round-off floor (accepted, flagged).
            let events = full.then_some(lap.stats.events);
            let convergence = iteration.judge(residual, lap.round_off_floor, events);
            if let Some(convergence) = convergence {
                if let (Some(p), None) = (probes, probe_now) {
                    Self::trace_room(trace, p.len());
                    self.drive_into::<true, ONLY_YDOT>((road, table), z, trace, p, lap)?;
                }
                out.residual = residual;
                out.laps = laps;
                out.convergence = convergence;
                return Ok(());
            }
            // Under a limit that may give up early: the residuals say no periodic lap within
            // the laps left (see crate::residual_trend::will_not_converge).
            if iteration.gives_up() {
                break;
            }
            // A Newton step that made things worse: fall back to the previous lap's end state
            // (a plain iteration) and stop trying Newton. Only a lap started from a Newton step
            // is judged so: a plain lap whose residual grows is the lap map's own behaviour
            // (near the edge of a stick band, say), and going back to its start would drive the
            // same lap again, for ever.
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
            // A lap that ends stuck where the friction holds over the whole next lap has
            // reached a fixed point: the next lap sticks throughout and repeats. Newton would
            // extrapolate instead, to the edge of the stick band (see [`Self::sticks_all_lap`]).
            let newton = if newton_ok && !self.sticks_all_lap(road, lap.end_state, &mut accel) {
                self.newton_start(road, lap)
            } else {
                None
            };
            from_newton = newton.is_some();
            z = newton.unwrap_or(lap.end_state);
        }
        Err(iteration.not_periodic())
    }

    /// The least and the largest road acceleration `ü` [m/s²] under the wheel over a lap of
    /// `road` at `speed`: `ü = v² u''` is linear on each knot interval, so its extremes are
    /// among the knot values of both sides.
    pub(super) fn road_acceleration_range(road: RoadView<'_>, speed: f64) -> (f64, f64) {
        let (v2, dx) = (speed * speed, road.spacing());
        road.coefficients()
            .iter()
            .flat_map(|c| [2.0 * v2 * c[2], 2.0 * v2 * (c[2] + 3.0 * c[3] * dx)])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), a| {
                (lo.min(a), hi.max(a))
            })
    }

    /// Whether `state` sticks and its friction holds over a whole lap from it: the friction
    /// force needed, `f = −m ü − c x` at the fixed deflection `x`, stays inside `[−R, R]` for
    /// every road acceleration in `accel` (the lap's range, from
    /// [`Self::road_acceleration_range`], made here on first use where `None`; `f` is linear
    /// in `ü`, so its ends decide), with a
    /// margin of `1e-9 R` for the rounding of `x` across the knots.
    ///
    /// Such a state is a fixed point of the lap map (a lap stuck throughout ends where it
    /// started), while the lap map's Jacobian at the lap that reached it carries the slip
    /// before the stick (the stick projection zeroes only its velocity row): on a road whose
    /// friction holds the car all lap (a nearly flat one) the Newton estimate then lands on
    /// the edge of the band of stuck fixed points, `|c x| = R`, where the car creeps along
    /// the edge lap after lap at velocities far above the tolerance relative to the lap's
    /// (the road ripple's) velocity scale, and never closes.
    pub(super) fn sticks_all_lap(
        &self,
        road: RoadView<'_>,
        state: State,
        accel: &mut Option<(f64, f64)>,
    ) -> bool {
        if state.mode != Mode::Stick || self.friction <= 0.0 {
            return false;
        }
        let (accel_min, accel_max) =
            *accel.get_or_insert_with(|| Self::road_acceleration_range(road, self.speed));
        let x = state.y - road.coefficients()[0][0];
        let limit = self.friction * (1.0 - 1e-9);
        [accel_min, accel_max]
            .iter()
            .all(|&a| self.stick_force_needed(x, a).abs() <= limit)
    }

    /// Relative residual between a lap's end and start.
    /// (The mode is not compared: at `w = 0` a stick and a slip start are the same state.)
    pub(super) fn residual(lap: &Lap) -> f64 {
        let dy = (lap.end_state.y - lap.start_state.y).abs();
        let dv = (lap.end_state.ydot - lap.start_state.ydot).abs();
        Self::relative(dy, lap.scale_y).max(Self::relative(dv, lap.scale_ydot))
    }

    /// `d / s`, with 0/0 = 0 and d/0 = ∞.
    pub(super) fn relative(d: f64, s: f64) -> f64 {
        if s > 0.0 {
            d / s
        } else if d == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }

    /// The Newton estimate `z + (I − J)⁻¹ (P(z) − z)` of the lap map's fixed point
    /// ([`newton_2x2`]), with a slip mode of the sign of its `w` (stick kept).
    pub(super) fn newton_start(&self, road: RoadView<'_>, lap: &Lap) -> Option<State> {
        let (a, b) = (lap.start_state, lap.end_state);
        let (y, ydot) = newton_2x2(lap.jacobian, (a.y, a.ydot), (b.y, b.ydot))?;
        let c0 = road.coefficients()[0];
        let w = ydot - self.speed * c0[1];
        let mode = if lap.end_state.mode == Mode::Stick {
            Mode::Stick
        } else if w > 0.0 {
            Mode::SlipPositive
        } else if w < 0.0 {
            Mode::SlipNegative
        } else {
            lap.end_state.mode
        };
        Some(State { y, ydot, mode })
    }
}
