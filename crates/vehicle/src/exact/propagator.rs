//! Building the exact propagator, its accessors and the public lap drivers.

use super::linalg::transition;
use super::{
    ExactError, ExactQuarterCar, Lap, LapWorkspace, MAX_SUBINTERVAL_FRACTION, Mode, RoadView,
    SlipMode, State, SteadyLap, TracePoint,
};
use crate::QuarterCar;
use crate::steady::LapLimit;

impl ExactQuarterCar {
    /// Builds the propagator for `car` at speed `speed` [m/s] over a road with knot spacing
    /// `spacing` [m].
    ///
    /// Errors: `c₃ ≠ 0` ([`ExactError::CubicStiffness`]); `m ≤ 0`, `c ≤ 0`, `d < 0`, `|ζ| > 1`,
    /// `R < 0`, `v ≤ 0`, `Δx ≤ 0` or any non-finite value ([`ExactError::InvalidParameter`]).
    pub fn new(car: &QuarterCar, speed: f64, spacing: f64) -> Result<Self, ExactError> {
        let s = &car.suspension;
        if s.cubic_stiffness != 0.0 {
            return Err(ExactError::CubicStiffness {
                cubic_stiffness: s.cubic_stiffness,
            });
        }
        let check = |name: &'static str, value: f64, ok: bool, requirement: &'static str| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(ExactError::InvalidParameter {
                    name,
                    value,
                    requirement,
                })
            }
        };
        check("mass", car.mass, car.mass > 0.0, "positive and finite")?;
        check(
            "stiffness",
            s.stiffness,
            s.stiffness > 0.0,
            "positive and finite",
        )?;
        check(
            "damping",
            s.damping,
            s.damping >= 0.0,
            "non-negative and finite",
        )?;
        check(
            "bilinear",
            s.bilinear,
            s.bilinear.abs() <= 1.0,
            "in [-1, 1] (both damping branches non-negative)",
        )?;
        check(
            "friction",
            s.friction,
            s.friction >= 0.0,
            "non-negative and finite",
        )?;
        check("speed", speed, speed > 0.0, "positive and finite")?;
        check("spacing", spacing, spacing > 0.0, "positive and finite")?;
        let m = car.mass;
        let b = s.stiffness / m;
        let half = 0.5 * spacing / speed;
        let mode = |sign: f64| {
            let damping = s.slip_damping(sign);
            let a = damping / m;
            SlipMode {
                sign,
                damping,
                a,
                friction: sign * s.friction,
                friction_accel: sign * s.friction / m,
                phi: transition(a, b, half),
            }
        };
        // The event search's assumption (at most one sign change of ẇ per sub-interval): split
        // the half step when it is longer than MAX_SUBINTERVAL_FRACTION of the shortest half
        // period π/ω_d of the underdamped slip modes.
        let shortest_half_period = [1.0, -1.0]
            .iter()
            .map(|sign| {
                let alpha = 0.5 * s.slip_damping(*sign) / m;
                let wd2 = b - alpha * alpha;
                if wd2 > 0.0 {
                    std::f64::consts::PI / wd2.sqrt()
                } else {
                    f64::INFINITY
                }
            })
            .fold(f64::INFINITY, f64::min);
        let sub = if s.bilinear == 0.0 && s.friction == 0.0 {
            1 // no events: nothing to search
        } else {
            let ratio = half / (MAX_SUBINTERVAL_FRACTION * shortest_half_period);
            if ratio > 1.0 {
                // `ratio` is finite here (a finite half step over a positive period)
                ratio.ceil().min(1e9) as usize
            } else {
                1
            }
        };
        let sub_len = half / sub as f64;
        let slip = [mode(1.0), mode(-1.0)];
        let phi_sub = if sub == 1 {
            [slip[0].phi, slip[1].phi]
        } else {
            [
                transition(slip[0].a, b, sub_len),
                transition(slip[1].a, b, sub_len),
            ]
        };
        Ok(Self {
            sub,
            sub_len,
            phi_sub,
            mass: m,
            stiffness: s.stiffness,
            friction: s.friction,
            speed,
            spacing,
            half,
            b,
            inv_b: m / s.stiffness,
            inv_mass: 1.0 / m,
            slip,
            smooth: s.bilinear == 0.0 && s.friction == 0.0,
            force_statistics: true,
        })
    }

    /// The same propagator without the lap's force statistics: [`Lap::force_mean`],
    /// [`Lap::force_std`] and [`Lap::force_min`] are NaN, and the lap skips their integrals
    /// (about a tenth of a lap with loads). Loads, states, counters, the Jacobian and every
    /// event are the same, bit for bit. For a caller that takes its statistics from the loads.
    pub fn without_force_statistics(mut self) -> Self {
        self.force_statistics = false;
        self
    }

    /// Speed v [m/s].
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Knot spacing Δx [m] the propagator was built for.
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Equal sub-intervals into which each half knot interval is split for the event search:
    /// 1 normally; more when the half interval `Δx/(2v)` lasts longer than
    /// [`MAX_SUBINTERVAL_FRACTION`] of the shortest half period of the slip modes (very low
    /// speed or coarse sampling), which keeps the search exact (also in [`LapStats`](super::LapStats)).
    pub fn subintervals(&self) -> usize {
        self.sub
    }

    /// Lap duration `N Δx / v` [s] on `road`.
    pub fn lap_duration(&self, road: RoadView<'_>) -> f64 {
        road.ring_length() / self.speed
    }

    /// Drives one lap from `start` (at knot 0, t = 0) and returns the cell loads, end state,
    /// counters, force statistics and the lap map's Jacobian.
    pub fn drive_lap(&self, road: RoadView<'_>, start: State) -> Result<Lap, ExactError> {
        self.drive::<true>(road, start, &mut [], &[])
    }

    /// Like [`Self::drive_lap`], and also returns the motion at the wheel positions `positions`
    /// [m] (any order; wrapped onto the ring `[0, N Δx)`), for plots.
    pub fn trace_lap(
        &self,
        road: RoadView<'_>,
        start: State,
        positions: &[f64],
    ) -> Result<(Lap, Vec<TracePoint>), ExactError> {
        let probes = self.probes(road, positions)?;
        let mut trace = Self::blank_trace(positions.len());
        let lap = self.drive::<true>(road, start, &mut trace, &probes)?;
        Ok((lap, trace))
    }

    /// Like [`Self::steady_lap`], and also returns the motion of the periodic lap at the wheel
    /// positions `positions` [m] (as [`Self::trace_lap`]), without driving an extra lap.
    pub fn steady_trace_lap(
        &self,
        road: RoadView<'_>,
        start: State,
        tol: f64,
        max_laps: impl Into<LapLimit>,
        positions: &[f64],
    ) -> Result<(SteadyLap, Vec<TracePoint>), ExactError> {
        let probes = self.probes(road, positions)?;
        self.steady(road, start, tol, max_laps, Some(&probes))
    }

    /// [`Self::steady_trace_lap`] into `work` ([`LapWorkspace::steady`] and
    /// [`LapWorkspace::trace`]): the same lap and trace, bit for bit, and no allocation once the
    /// workspace has held a lap of this ring and this many positions.
    pub fn steady_trace_lap_into(
        &self,
        road: RoadView<'_>,
        start: State,
        tol: f64,
        max_laps: impl Into<LapLimit>,
        positions: &[f64],
        work: &mut LapWorkspace,
    ) -> Result<(), ExactError> {
        self.steady_probed_into::<false>(road, start, (tol, max_laps.into()), positions, work)
    }

    /// [`Self::steady_trace_lap_into`] for a caller that reads only the velocities of the
    /// trace (the load windows' momentum): the same lap bit for bit, and trace points whose
    /// `ydot` [m/s], `x`, `t` and `mode` are those of [`Self::steady_trace_lap_into`], bit for
    /// bit, while their `y` and `force` are NaN (not computed).
    pub fn steady_velocity_lap_into(
        &self,
        road: RoadView<'_>,
        start: State,
        tol: f64,
        max_laps: impl Into<LapLimit>,
        positions: &[f64],
        work: &mut LapWorkspace,
    ) -> Result<(), ExactError> {
        self.steady_probed_into::<true>(road, start, (tol, max_laps.into()), positions, work)
    }

    /// The steady lap probed at `positions` into `work`, the probes made again only where they
    /// changed; `ONLY_YDOT` as for [`Self::steady_velocity_lap_into`].
    fn steady_probed_into<const ONLY_YDOT: bool>(
        &self,
        road: RoadView<'_>,
        start: State,
        (tol, max_laps): (f64, LapLimit),
        positions: &[f64],
        work: &mut LapWorkspace,
    ) -> Result<(), ExactError> {
        let LapWorkspace {
            steady,
            trace,
            probes,
            table,
            ..
        } = work;
        let probes = probes.probes(self, road, positions)?;
        let bufs = (trace, table);
        self.steady_into::<ONLY_YDOT>(road, start, (tol, max_laps), Some(probes), bufs, steady)
    }

    /// `count` placeholder trace points, overwritten by [`Self::drive`] at each probe's index
    /// (every probe lies on some half step, so none stays blank).
    pub(super) fn blank_trace(count: usize) -> Vec<TracePoint> {
        let mut trace = Vec::new();
        Self::blank_trace_into(&mut trace, count);
        trace
    }

    /// Room for `count` trace points in `trace`: kept as they are where it holds `count`
    /// already (a probed lap overwrites every one), else [`Self::blank_trace_into`].
    pub(super) fn trace_room(trace: &mut Vec<TracePoint>, count: usize) {
        if trace.len() != count {
            Self::blank_trace_into(trace, count);
        }
    }

    /// [`Self::blank_trace`] into `trace`, reusing its storage.
    pub(super) fn blank_trace_into(trace: &mut Vec<TracePoint>, count: usize) {
        let blank = TracePoint {
            x: 0.0,
            t: 0.0,
            y: 0.0,
            ydot: 0.0,
            force: 0.0,
            mode: Mode::Stick,
        };
        trace.clear();
        trace.resize(count, blank);
    }
}
