//! The lumped quarter car under unilateral contact ([`LumpedUnilateralDriver`]): the glued
//! driver's lap, driven again with the flight mode (exact or general) where it pulls.

use crate::config::PassageConfig;
use crate::driver::{Driver, SteadyLapDriver, check_general, check_ring};
use crate::error::{PassageError, WarmStartMismatch};
use crate::lap::{
    Lap, LapRequest, LapRun, LapStats, WheelContact, probed_window_means_into, window_edges,
};
use crate::transient::entry_height;
use crate::warm::{Extrapolation, WarmStart, steady_from_extrapolated};
use crate::wheeled::{
    OneWheel, flying_lap, one_wheel_lap, quarter_loads, start_of, unilateral_statistics,
};
use crate::work::PassageWork;
use nalgebra::SVector;
use washboard_road::{PeriodicCubicSpline, RoadProfile};
use washboard_vehicle::exact::RoadView;
use washboard_vehicle::exact::flight::{ContactEventKind, ExactFlightQuarterCar, FlightState};
use washboard_vehicle::hybrid::{LumpedFlightModel, count_flights};
use washboard_vehicle::{ContactMode, QuarterCar};

/// The largest modulus of the eigenvalues of a 2×2 matrix (NaN where an entry is not finite).
fn spectral_radius(j: [[f64; 2]; 2]) -> f64 {
    let half_trace = 0.5 * (j[0][0] + j[1][1]);
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let disc = half_trace * half_trace - det;
    if disc >= 0.0 {
        half_trace.abs() + disc.sqrt()
    } else {
        det.sqrt()
    }
}

/// The lumped quarter car under unilateral contact: each lap is first driven glued by the
/// `glued` driver (the exact path or the general one, as for bilateral contact, so a run without
/// lift-off is bit for bit the bilateral one); where that lap shows the wheel pulled
/// (**check:** its minimum window-mean total contact force below zero, i.e. somewhere the glued
/// road pulled the car on average over a load window), the lap is driven again with the flight
/// mode, from the same warm start. A lap that starts in flight (a warm start from such a lap) is
/// driven with the flight mode directly.
///
/// The flight mode's lap: where the glued driver is the exact path (piecewise-linear
/// suspension, no cubic spring), the exact flight mode of the vehicle crate
/// ([`ExactFlightQuarterCar`]: closed-form flight and contact, Newton on the lap map), else, and
/// wherever that search fails (no periodic state, too many switches), the general path's flight
/// model ([`LumpedFlightModel`] on the event-aware integrator). Both record the same loads (window
/// means from momentum), flight statistics and warm start (`WarmStart::General` of
/// `[y, ẏ]`, the mode and the flight flag).
///
/// Limitation (stated here, where it is made): a pull shorter than the load window whose
/// window mean stays compressive is not seen by the check; the glued lap is kept then.
#[derive(Debug, Clone)]
pub struct LumpedUnilateralDriver {
    car: QuarterCar,
    glued: Box<Driver>,
    /// The exact flight mode at the configuration's speed, spacing and gravity, where `glued`
    /// is the exact path.
    exact_flight: Option<Box<ExactFlightQuarterCar>>,
}

impl LumpedUnilateralDriver {
    /// The driver over `glued` (the driver the bilateral contact would use) for `car`; checks
    /// the static load `m g > 0`. Where `glued` is the exact path, the exact flight mode is
    /// built too (errors: those of [`ExactFlightQuarterCar::new`]).
    pub fn new(
        car: &QuarterCar,
        glued: Driver,
        config: &PassageConfig,
    ) -> Result<Self, PassageError> {
        let flat = check_ring(config)?;
        LumpedFlightModel::new(*car, &flat, config.speed, config.gravity)?;
        let exact_flight = match glued {
            Driver::Exact(_) => Some(Box::new(ExactFlightQuarterCar::new(
                car,
                config.speed,
                config.spacing,
                config.gravity,
            )?)),
            _ => None,
        };
        Ok(Self {
            car: *car,
            glued: Box::new(glued),
            exact_flight,
        })
    }

    /// Whether the flying laps are driven on the exact flight mode (the glued driver is the
    /// exact path), with the general path as the fallback.
    pub fn flies_exactly(&self) -> bool {
        self.exact_flight.is_some()
    }

    /// The glued (bilateral) driver behind it.
    pub fn glued(&self) -> &Driver {
        &self.glued
    }

    /// The lap `run` asks for with the flight mode: a periodic lap on the exact flight mode
    /// where there is one and its search succeeds, else on the general path
    /// ([`Self::general_flight_lap`]).
    fn flight_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        run: LapRun<'_>,
        work: &mut PassageWork,
    ) -> Result<Lap, PassageError> {
        if let (Some(exact), LapRun::Periodic(warm)) = (&self.exact_flight, run)
            && let Some(lap) = self.exact_flight_lap(exact, config, road, warm, work)
        {
            return Ok(lap);
        }
        self.general_flight_lap(config, road, run)
    }

    /// The periodic lap on the exact flight mode from `warm` (a general warm start `[y, ẏ]` with
    /// its mode and flight flag, an exact one on the road, or `None`: at rest on the road at
    /// the entry), recorded as the general path records it: window means of `−m ẏ` probed at
    /// the window edges with a patch, the exact path's cell means with point contact; the
    /// flight statistics from the lap's lift-offs and landings; the warm start the lap's end
    /// state (periodic to the tolerance), as `WarmStart::General` with the class's drift
    /// ([`WarmStart::general_after`]).
    ///
    /// A general warm start with a drift recorded at this speed starts extrapolated
    /// ([`WarmStart::general_start`]: on a road that changes steadily between vehicles the
    /// first lap lands nearer the periodic state, and Newton needs fewer laps), and from its
    /// periodic state itself where the extrapolated search fails.
    ///
    /// `None` (the caller falls back to the general path, which reports any error itself):
    /// a warm start of another shape, an error of [`ExactFlightQuarterCar::steady_lap`] (no
    /// periodic state within the laps allowed among them), and a periodic lap that is
    /// **unstable** (**check:** the spectral radius of its lap map's Jacobian at least 1, or
    /// not finite). Newton finds unstable periodic laps as readily as stable ones, while a car
    /// that drives lap after lap (and the general path's lap iteration) only settles on stable
    /// ones. (Several *stable* periodic laps can coexist on one road with flights: Newton may
    /// then settle on another one than lap iteration from the same start; seen on fig7 at
    /// vehicle 218, a lap on the road 80 % of the time where lap iteration finds one on it
    /// 44 %, both with the residual below the tolerance.)
    fn exact_flight_lap(
        &self,
        exact: &ExactFlightQuarterCar,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
        work: &mut PassageWork,
    ) -> Option<Lap> {
        let (start, plain) = match warm {
            None => {
                let rest = FlightState {
                    y: entry_height(road),
                    ydot: 0.0,
                    // a placeholder: the start's mode is reconciled with the road
                    mode: ContactMode::SlipNegative,
                    flight: false,
                };
                (rest, None)
            }
            Some(w @ WarmStart::General { state, modes, .. }) => {
                check_general(w, 2, 1).ok()?;
                let at = |y: &[f64]| FlightState {
                    y: y[0],
                    ydot: y[1],
                    mode: modes[0],
                    flight: w.flies(0),
                };
                let extrapolated = w
                    .general_start(config.speed, Extrapolation::Linear)
                    .unwrap_or_else(|| state.clone());
                let plain = at(state);
                let start = at(&extrapolated);
                (start, (start != plain).then_some(plain))
            }
            Some(WarmStart::Exact { y, ydot, mode, .. }) => {
                let on_road = FlightState {
                    y: *y,
                    ydot: *ydot,
                    mode: *mode,
                    flight: false,
                };
                (on_road, None)
            }
        };
        let positions = window_edges(config, &mut work.positions);
        let view = RoadView::from_spline(road);
        let (tol, max_laps) = (config.steady.tol, config.steady.limit());
        let exact_work = &mut work.exact;
        steady_from_extrapolated(start, plain, |start| {
            exact
                .steady_lap_into(view, start, tol, max_laps, positions, exact_work)
                .map(|_| ())
        })
        .ok()?;
        let steady = work.exact.flight();
        let lap = &steady.lap;
        // (NaN, a Jacobian that is not finite, counts as unstable)
        if spectral_radius(lap.jacobian).partial_cmp(&1.0) != Some(std::cmp::Ordering::Less) {
            return None;
        }
        let mut loads = Vec::new();
        if positions.is_empty() {
            loads.extend_from_slice(&lap.loads);
        } else {
            let probed = lap.probes.iter().map(|p| p.ydot);
            let change = lap.end_state.ydot - lap.start_state.ydot;
            let scratch = (&mut work.ydot, &mut work.t_in, &mut work.t_out);
            let weights = (change, -self.car.mass);
            probed_window_means_into(&mut loads, config, probed, weights, scratch);
        }
        let (dynamic_load_coefficient, min_contact_force) =
            unilateral_statistics(&[(&loads, exact.static_load())]);
        let c = count_flights(
            0.0,
            lap.duration,
            lap.start_state.flight,
            lap.contact_events
                .iter()
                .map(|e| (e.t, e.kind == ContactEventKind::LiftOff)),
        );
        let end = lap.end_state;
        let warm = if c.flights == 0 && !end.flight {
            // on the road all lap: the next vehicle tries the glued lap first again
            WarmStart::exact_after(None, config.speed, (end.y, end.ydot, end.mode))
        } else {
            WarmStart::general_after(
                warm,
                config.speed,
                vec![end.y, end.ydot],
                vec![end.mode],
                vec![end.flight],
            )
        };
        Some(Lap {
            loads,
            stats: LapStats {
                laps: steady.laps,
                residual: steady.residual,
                steps: lap.substeps,
                events: lap.events,
                dynamic_load_coefficient,
                min_contact_force,
            },
            contact: vec![WheelContact {
                flights: c.flights,
                contact_fraction: c.contact_fraction,
                longest_flight: c.longest_flight,
            }],
            warm,
        })
    }

    /// The lap `run` asks for on the general path with the flight mode (periodic from a warm
    /// start or the entry state, which is also its rest state, or transient from the entry).
    fn general_flight_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        run: LapRun<'_>,
    ) -> Result<Lap, PassageError> {
        let model = LumpedFlightModel::new(self.car, road, config.speed, config.gravity)?;
        let u0 = road.elevation(0.0);
        let start = start_of::<1, 2>(run.warm(), SVector::<f64, 2>::from([u0, 0.0]))?;
        let settle = |y: &SVector<f64, 2>, m| model.settle_contact(0.0, y, m);
        let lap = one_wheel_lap(&OneWheel(&model), start, settle, config, run)?;
        let m = self.car.mass;
        let loads = quarter_loads(&lap, config, |y| m * y[1]);
        let (dlc, min_contact) = unilateral_statistics(&[(&loads, m * config.gravity)]);
        Ok(flying_lap(&lap, config, loads, (dlc, min_contact)))
    }
}

impl LumpedUnilateralDriver {
    /// Whether `warm` comes from a lap of the flight mode that lifted off: a general warm
    /// start while the glued driver is the exact path (there is an exact flight mode only
    /// then; a glued exact lap, and a flight lap that never lifted off, hand on an exact one,
    /// see [`Self::exact_flight_lap`]). The
    /// next lap is then driven with the flight mode directly: the wheel that flew on the
    /// previous vehicle's road most likely flies on this one, and the glued lap driven first
    /// would cost its laps for nothing. Where this lap does not lift off after all, the
    /// flight mode's lap is the glued motion (the same model while in contact) to the
    /// tolerance, and the glued-first order resumes with the next vehicle.
    fn flew_before(&self, warm: Option<&WarmStart>) -> bool {
        self.exact_flight.is_some() && matches!(warm, Some(WarmStart::General { .. }))
    }

    /// The warm start of the glued driver: a flight lap's general state that ends on the road,
    /// read as the exact path's state where the glued driver is exact; `None` where the warm
    /// start flies (the flight lap takes it as it is).
    fn glued_warm(
        &self,
        warm: Option<&WarmStart>,
    ) -> Result<Option<Option<WarmStart>>, PassageError> {
        Ok(match warm {
            Some(w) if w.flies(0) => None,
            Some(w @ WarmStart::General { state, modes, .. })
                if matches!(*self.glued, Driver::Exact(_)) =>
            {
                check_general(w, 2, 1).map_err(PassageError::WarmStart)?;
                Some(Some(WarmStart::exact(state[0], state[1], modes[0])))
            }
            _ => Some(None),
        })
    }
}

impl SteadyLapDriver for LumpedUnilateralDriver {
    /// The periodic lap: the glued driver's lap in place (no allocation on the exact path while
    /// the wheel stays on the road); a lap that pulls is driven again with the flight mode.
    ///
    /// The transient passage: on the general path with the flight mode from the start (it is
    /// the unilateral model itself, exact in contact too), so that a lift-off anywhere in the
    /// approach is flown, not glued: no glued lap first (unlike the periodic lap), and so no
    /// bit-for-bit agreement with the bilateral car's transient where the wheel never lifts.
    fn lap_into(&self, request: LapRequest<'_>, lap: &mut Lap) -> Result<(), PassageError> {
        let (config, road, run, work) = (request.config, request.road, request.run, request.work);
        let LapRun::Periodic(warm) = run else {
            *lap = self.flight_lap(config, road, run, work)?;
            return Ok(());
        };
        let Some(converted) = self.glued_warm(warm)? else {
            *lap = self.flight_lap(config, road, run, work)?;
            return Ok(());
        };
        let glued_warm = converted.as_ref().or(warm);
        if self.flew_before(warm) {
            *lap = self.flight_lap(config, road, run, work)?;
            return Ok(());
        }
        self.glued
            .steady_lap_into(config, road, glued_warm, work, lap)?;
        if lap.stats.min_contact_force < 0.0 {
            *lap = self.flight_lap(config, road, LapRun::Periodic(glued_warm), work)?;
        }
        Ok(())
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        vec![self.car.mass * gravity]
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), WarmStartMismatch> {
        match warm {
            WarmStart::General { .. } => check_general(warm, 2, 1),
            w => self.glued.accepts(w),
        }
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        self.glued.describe(config)
    }

    fn exact_subintervals(&self) -> Option<usize> {
        self.glued.exact_subintervals()
    }
    /// The glued driver's test: every periodic lap is first driven glued (a flying lap on the
    /// general path is tested where it is driven).
    fn check_stiffness(&self, config: &PassageConfig) -> Result<(), PassageError> {
        self.glued.check_stiffness(config)
    }
}
