//! The general-path drivers of the vehicles that can leave the road: the two-mass quarter car
//! ([`WheeledQuarterDriver`]), the wheeled half car ([`WheeledHalfDriver`]) and the lumped quarter
//! car under unilateral contact ([`LumpedUnilateralDriver`]), with each wheel's flight
//! statistics ([`WheelContact`]) from the recorded lap's events.

use crate::config::PassageConfig;
use crate::driver::{
    Driver, SteadyLapDriver, check_general, check_ring, check_road, general_words,
};
use crate::error::PassageError;
use crate::general::{GeneralLap, Run, general_lap};
use crate::lap::{
    Lap, LapStats, WheelContact, load_statistics, window_edges, window_means, window_times_into,
};
use crate::transient::{axle_entry, entry_height};
use crate::warm::{WarmStart, steady_from_extrapolated};
use crate::work::PassageWork;
use nalgebra::SVector;
use washboard_integrator::Start;
use washboard_road::{PeriodicCubicSpline, RoadProfile};
use washboard_vehicle::exact::RoadView;
use washboard_vehicle::exact::flight::{ContactEventKind, ExactFlightQuarterCar, FlightState};
use washboard_vehicle::hybrid::{
    AxleMode, LumpedFlightModel, WheelMode, WheeledHalfModel, WheeledQuarterModel, count_flights,
    wheeled_half_static_loads,
};
use washboard_vehicle::{ContactLaw, ContactMode, QuarterCar, WheeledHalfCar, WheeledQuarterCar};

/// Per wheel, the flight statistics of a recorded lap from its start mode and events.
fn contacts<const W: usize, const N: usize>(
    lap: &GeneralLap<[AxleMode; W], N>,
    period: f64,
) -> Vec<WheelContact> {
    let start = lap.start.mode.unwrap_or(lap.solution.mode);
    (0..W)
        .map(|i| {
            let c = count_flights(
                lap.start.t,
                period,
                start[i].flight,
                lap.solution.events.iter().map(|e| (e.t, e.to[i].flight)),
            );
            WheelContact {
                flights: c.flights,
                contact_fraction: c.contact_fraction,
                longest_flight: c.longest_flight,
            }
        })
        .collect()
}

/// The warm start of a recorded lap (its periodic start state, or a transient lap's end
/// state, with its end modes and flights).
fn warm_of<const W: usize, const N: usize>(lap: &GeneralLap<[AxleMode; W], N>) -> WarmStart {
    WarmStart::general(
        lap.next_state().iter().copied().collect(),
        lap.solution.mode.iter().map(|m| m.suspension).collect(),
        lap.solution.mode.iter().map(|m| m.flight).collect(),
    )
}

/// A general start from `warm` (checked against `len` states and `W` wheels), or `rest`.
fn start_of<const W: usize, const N: usize>(
    warm: Option<&WarmStart>,
    rest: SVector<f64, N>,
) -> Result<Start<[AxleMode; W], N>, PassageError> {
    match warm {
        None => Ok(Start::new(0.0, rest)),
        Some(w @ WarmStart::General { state, modes, .. }) => {
            check_general(w, N, W).map_err(PassageError::WarmStart)?;
            let mut mode = [AxleMode::ground(WheelMode::SlipPositive); W];
            for (i, m) in mode.iter_mut().enumerate() {
                *m = AxleMode {
                    suspension: modes[i],
                    flight: w.flies(i),
                };
            }
            Ok(Start {
                t: 0.0,
                y: SVector::from_iterator(state.iter().copied()),
                mode: Some(mode),
                step: None,
            })
        }
        Some(WarmStart::Exact { y, ydot, mode, .. }) if N == 2 && W == 1 => {
            let mut v = SVector::<f64, N>::zeros();
            v[0] = *y;
            v[1] = *ydot;
            Ok(Start {
                t: 0.0,
                y: v,
                mode: Some([AxleMode::ground(*mode); W]),
                step: None,
            })
        }
        Some(WarmStart::Exact { .. }) => Err(PassageError::WarmStart(
            "belongs to the exact path, this run uses the general integrator".into(),
        )),
    }
}

/// The mode of a one-wheel model as the one-wheel array the lap helpers take.
#[derive(Debug, Clone, Copy)]
struct OneWheel<'m, S>(&'m S);

macro_rules! one_wheel {
    ($model:ty, $n:literal) => {
        impl<R> washboard_integrator::PiecewiseSmooth<$n> for OneWheel<'_, $model>
        where
            R: washboard_vehicle::hybrid::RoadCurvature + ?Sized,
        {
            type Mode = [AxleMode; 1];
            fn num_switching(&self) -> usize {
                self.0.num_switching()
            }
            fn fastest_rate(&self) -> Option<f64> {
                self.0.fastest_rate()
            }
            fn next_breakpoint(&self, t: f64) -> Option<f64> {
                self.0.next_breakpoint(t)
            }
            #[inline]
            fn rhs(&self, m: &[AxleMode; 1], t: f64, y: &SVector<f64, $n>) -> SVector<f64, $n> {
                self.0.rhs(&m[0], t, y)
            }
            #[inline]
            fn switching(&self, m: &[AxleMode; 1], t: f64, y: &SVector<f64, $n>, g: &mut [f64]) {
                self.0.switching(&m[0], t, y, g)
            }
            fn direction(&self, m: &[AxleMode; 1], i: usize) -> washboard_integrator::Direction {
                self.0.direction(&m[0], i)
            }
            fn event(
                &self,
                m: &[AxleMode; 1],
                i: usize,
                t: f64,
                y: &SVector<f64, $n>,
            ) -> washboard_integrator::Transition<[AxleMode; 1], $n> {
                let tr = self.0.event(&m[0], i, t, y);
                washboard_integrator::Transition {
                    mode: [tr.mode],
                    state: tr.state,
                }
            }
            fn events(
                &self,
                m: &[AxleMode; 1],
                i: &[usize],
                t: f64,
                y: &SVector<f64, $n>,
            ) -> washboard_integrator::Transition<[AxleMode; 1], $n> {
                let tr = self.0.events(&m[0], i, t, y);
                washboard_integrator::Transition {
                    mode: [tr.mode],
                    state: tr.state,
                }
            }
            fn initial_mode(&self, t: f64, y: &SVector<f64, $n>) -> [AxleMode; 1] {
                [self.0.initial_mode(t, y)]
            }
        }
    };
}
one_wheel!(WheeledQuarterModel<'_, R>, 4);
one_wheel!(LumpedFlightModel<'_, R>, 2);

/// Window-mean tyre loads of a one-wheel lap whose total momentum is `p(y)` (`Ṗ = −F_t`).
fn quarter_loads<const N: usize>(
    lap: &GeneralLap<[AxleMode; 1], N>,
    config: &PassageConfig,
    p: impl Fn(&SVector<f64, N>) -> f64,
) -> Vec<f64> {
    let w = config.half_width();
    let q = |k: usize| -> Vec<f64> { lap.samples[k].iter().map(&p).collect() };
    window_means(
        &lap.times[0],
        &q(0),
        &lap.times[1],
        &q(1),
        p(&lap.solution.y) - p(&lap.start.y),
        2.0 * w / config.speed,
        -1.0,
    )
}

/// [`load_statistics`] of a lap that can fly: the minimum contact force is the total force
/// (zero in flight, never below). A window wholly in flight has the total force `S − S` up to
/// a few roundings of S (its load from momentum), so values within 1e-9 S below zero are the
/// zero of flight and are reported as 0; a larger negative value (a pull, which the flight
/// modes exclude) is kept as is, so a fault stays visible.
fn unilateral_statistics(wheels: &[(&[f64], f64)]) -> (f64, f64) {
    let (dlc, min) = load_statistics(wheels);
    let scale = wheels.iter().map(|w| w.1).fold(0.0, f64::max);
    (
        dlc,
        if min < 0.0 && min >= -1e-9 * scale {
            0.0
        } else {
            min
        },
    )
}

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

/// The two-mass quarter car (body, suspension, wheel, tyre) on the event-aware integrator.
#[derive(Debug, Clone, Copy)]
pub struct WheeledQuarterDriver {
    car: WheeledQuarterCar,
    contact: ContactLaw,
}

impl WheeledQuarterDriver {
    /// The driver; checks the car on a flat road (and its static load under unilateral
    /// contact).
    pub fn new(car: &WheeledQuarterCar, config: &PassageConfig) -> Result<Self, PassageError> {
        config.validate()?;
        let flat = check_ring(config)?;
        WheeledQuarterModel::new(*car, &flat, config.speed, config.gravity, config.contact)?;
        Ok(Self {
            car: *car,
            contact: config.contact,
        })
    }
}

impl WheeledQuarterDriver {
    /// The lap `run` asks for (periodic from a warm start or the entry state, which is also
    /// its rest state, or transient from the entry).
    fn lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        run: Run<'_>,
    ) -> Result<Lap, PassageError> {
        check_road(config, road)?;
        let model =
            WheeledQuarterModel::new(self.car, road, config.speed, config.gravity, self.contact)?;
        let u0 = entry_height(road);
        let rest = SVector::<f64, 4>::from([u0, 0.0, u0, 0.0]);
        let mut start = start_of::<1, 4>(run.warm(), rest)?;
        start.mode = start
            .mode
            .map(|[m]| [model.settle_contact(0.0, &start.y, m)]);
        let w = config.half_width();
        let lap = general_lap(
            &OneWheel(&model),
            start,
            config,
            &[(-w, 0.0), (w, 0.0)],
            run,
        )?;
        let (ms, mu) = (self.car.body.mass, self.car.wheel.mass);
        let loads = quarter_loads(&lap, config, |y| ms * y[1] + mu * y[3]);
        let (dlc, min_contact) = unilateral_statistics(&[(&loads, model.static_load())]);
        Ok(Lap {
            contact: contacts(&lap, config.period()),
            stats: lap.stats(dlc, min_contact),
            loads,
            warm: warm_of(&lap),
        })
    }
}

impl SteadyLapDriver for WheeledQuarterDriver {
    fn steady_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
    ) -> Result<Lap, PassageError> {
        self.lap(config, road, Run::Periodic(warm))
    }

    fn transient_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        approach_laps: usize,
        _work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        *lap = self.lap(config, road, Run::Transient { approach_laps })?;
        Ok(())
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        vec![self.car.total_mass() * gravity]
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), String> {
        check_general(warm, 4, 1)
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        general_words(config)
    }
}

/// The half car with a wheel and tyre per axle on the event-aware integrator.
#[derive(Debug, Clone, Copy)]
pub struct WheeledHalfDriver {
    car: WheeledHalfCar,
    contact: ContactLaw,
}

impl WheeledHalfDriver {
    /// The driver; checks the car on a flat road (and its static loads under unilateral
    /// contact).
    pub fn new(car: &WheeledHalfCar, config: &PassageConfig) -> Result<Self, PassageError> {
        config.validate()?;
        let flat = check_ring(config)?;
        WheeledHalfModel::new(*car, &flat, config.speed, config.gravity, config.contact)?;
        Ok(Self {
            car: *car,
            contact: config.contact,
        })
    }
}

impl WheeledHalfDriver {
    /// The lap `run` asks for (periodic from a warm start or the entry state, which is also
    /// its rest state, or transient from the entry).
    fn lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        run: Run<'_>,
    ) -> Result<Lap, PassageError> {
        check_road(config, road)?;
        let car = &self.car;
        let model = WheeledHalfModel::new(*car, road, config.speed, config.gravity, self.contact)?;
        let (sf, sr) = (car.body.front.distance, car.body.rear.distance);
        // at rest: the body on the chord of the two road points, each wheel on its road point
        let [z, theta, uf, ur] = axle_entry(road, sf, sr);
        let rest = SVector::<f64, 8>::from([z, 0.0, theta, 0.0, uf, 0.0, ur, 0.0]);
        let mut start = start_of::<2, 8>(run.warm(), rest)?;
        start.mode = start.mode.map(|m| model.settle_contact(0.0, &start.y, m));
        let w = config.half_width();
        let windows = [(-w, sf), (w, sf), (-w, -sr), (w, -sr)];
        let lap: GeneralLap<[AxleMode; 2], 8> = general_lap(&model, start, config, &windows, run)?;
        let dt = 2.0 * w / config.speed;
        let l = sf + sr;
        let (m, j) = (car.body.mass, car.body.inertia);
        let (muf, mur) = (car.front_wheel.mass, car.rear_wheel.mass);
        // each tyre's force is −dq/dt of q_f = (m s_r ż + J θ̇)/L + m_uf ẏ_uf and
        // q_r = (m s_f ż − J θ̇)/L + m_ur ẏ_ur (the module docs of the model)
        let qf = |y: &SVector<f64, 8>| (m * sr * y[1] + j * y[3]) / l + muf * y[5];
        let qr = |y: &SVector<f64, 8>| (m * sf * y[1] - j * y[3]) / l + mur * y[7];
        let means = |k: usize, q: &dyn Fn(&SVector<f64, 8>) -> f64| {
            let a: Vec<f64> = lap.samples[k].iter().map(q).collect();
            let b: Vec<f64> = lap.samples[k + 1].iter().map(q).collect();
            window_means(
                &lap.times[k],
                &a,
                &lap.times[k + 1],
                &b,
                q(&lap.solution.y) - q(&lap.start.y),
                dt,
                -1.0,
            )
        };
        let front = means(0, &qf);
        let rear = means(2, &qr);
        let [s_f, s_r] = model.static_loads();
        let (dlc, min_contact) = unilateral_statistics(&[(&front, s_f), (&rear, s_r)]);
        let loads = front.iter().zip(&rear).map(|(a, b)| a + b).collect();
        Ok(Lap {
            contact: contacts(&lap, config.period()),
            stats: lap.stats(dlc, min_contact),
            loads,
            warm: warm_of(&lap),
        })
    }
}

impl SteadyLapDriver for WheeledHalfDriver {
    fn steady_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
    ) -> Result<Lap, PassageError> {
        self.lap(config, road, Run::Periodic(warm))
    }

    fn transient_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        approach_laps: usize,
        _work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        *lap = self.lap(config, road, Run::Transient { approach_laps })?;
        Ok(())
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        wheeled_half_static_loads(&self.car, gravity).to_vec()
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), String> {
        check_general(warm, 8, 2)
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        general_words(config)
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
        run: Run<'_>,
        work: &mut PassageWork,
    ) -> Result<Lap, PassageError> {
        if let (Some(exact), Run::Periodic(warm)) = (&self.exact_flight, run)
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
                    .general_start(config.speed)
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
        let (tol, max_laps) = (config.steady.tol, config.steady.max_periods);
        let steady = steady_from_extrapolated(start, plain, |start| {
            exact.steady_lap(view, start, tol, max_laps, positions)
        })
        .ok()?;
        let lap = &steady.lap;
        // (NaN, a Jacobian that is not finite, counts as unstable)
        if spectral_radius(lap.jacobian).partial_cmp(&1.0) != Some(std::cmp::Ordering::Less) {
            return None;
        }
        let m = self.car.mass;
        let loads = if positions.is_empty() {
            lap.loads.clone()
        } else {
            let (n, dx, w) = (config.samples, config.spacing, config.half_width());
            work.ydot.clear();
            work.ydot.extend(lap.probes.iter().map(|p| p.ydot));
            window_times_into(&mut work.t_in, n, dx, config.speed, -w, 0.0);
            window_times_into(&mut work.t_out, n, dx, config.speed, w, 0.0);
            window_means(
                &work.t_in,
                &work.ydot[..n],
                &work.t_out,
                &work.ydot[n..],
                lap.end_state.ydot - lap.start_state.ydot,
                2.0 * w / config.speed,
                -m,
            )
        };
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
            warm: WarmStart::general_after(
                warm,
                config.speed,
                vec![end.y, end.ydot],
                vec![end.mode],
                vec![end.flight],
            ),
        })
    }

    /// The lap `run` asks for on the general path with the flight mode (periodic from a warm
    /// start or the entry state, which is also its rest state, or transient from the entry).
    fn general_flight_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        run: Run<'_>,
    ) -> Result<Lap, PassageError> {
        let model = LumpedFlightModel::new(self.car, road, config.speed, config.gravity)?;
        let u0 = road.elevation(0.0);
        let mut start = start_of::<1, 2>(run.warm(), SVector::<f64, 2>::from([u0, 0.0]))?;
        start.mode = start
            .mode
            .map(|[m]| [model.settle_contact(0.0, &start.y, m)]);
        let w = config.half_width();
        let lap = general_lap(
            &OneWheel(&model),
            start,
            config,
            &[(-w, 0.0), (w, 0.0)],
            run,
        )?;
        let m = self.car.mass;
        let loads = quarter_loads(&lap, config, |y| m * y[1]);
        let (dlc, min_contact) = unilateral_statistics(&[(&loads, m * config.gravity)]);
        Ok(Lap {
            contact: contacts(&lap, config.period()),
            stats: lap.stats(dlc, min_contact),
            loads,
            warm: warm_of(&lap),
        })
    }
}

impl LumpedUnilateralDriver {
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
    fn steady_lap(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
    ) -> Result<Lap, PassageError> {
        let mut lap = Lap::empty();
        self.steady_lap_into(config, road, warm, &mut PassageWork::new(), &mut lap)?;
        Ok(lap)
    }

    /// The glued driver's lap in place (no allocation on the exact path while the wheel stays
    /// on the road); a lap that pulls is driven again with the flight mode.
    fn steady_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        warm: Option<&WarmStart>,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        check_road(config, road)?;
        let Some(converted) = self.glued_warm(warm)? else {
            *lap = self.flight_lap(config, road, Run::Periodic(warm), work)?;
            return Ok(());
        };
        let glued_warm = converted.as_ref().or(warm);
        self.glued
            .steady_lap_into(config, road, glued_warm, work, lap)?;
        if lap.stats.min_contact_force < 0.0 {
            *lap = self.flight_lap(config, road, Run::Periodic(glued_warm), work)?;
        }
        Ok(())
    }

    /// The transient passage on the general path with the flight mode from the start (it is
    /// the unilateral model itself, exact in contact too), so that a lift-off anywhere in the
    /// approach is flown, not glued: no glued lap first (unlike the periodic lap), and so no
    /// bit-for-bit agreement with the bilateral car's transient where the wheel never lifts.
    fn transient_lap_into(
        &self,
        config: &PassageConfig,
        road: &PeriodicCubicSpline,
        approach_laps: usize,
        work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        check_road(config, road)?;
        *lap = self.flight_lap(config, road, Run::Transient { approach_laps }, work)?;
        Ok(())
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        vec![self.car.mass * gravity]
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), String> {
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
}
