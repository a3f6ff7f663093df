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
use crate::lap::{Lap, WheelContact, load_statistics, window_means};
use crate::transient::{axle_entry, entry_height};
use crate::warm::WarmStart;
use crate::work::PassageWork;
use nalgebra::SVector;
use washboard_integrator::Start;
use washboard_road::{PeriodicCubicSpline, RoadProfile};
use washboard_vehicle::hybrid::{
    AxleMode, LumpedFlightModel, WheelMode, WheeledHalfModel, WheeledQuarterModel, count_flights,
    wheeled_half_static_loads,
};
use washboard_vehicle::{ContactLaw, QuarterCar, WheeledHalfCar, WheeledQuarterCar};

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
/// road pulled the car on average over a load window), the lap is driven again on the general
/// path with the flight mode ([`LumpedFlightModel`]), from the same warm start. A lap that
/// starts in flight (a warm start from such a lap) is driven on the general path directly.
///
/// Limitation (stated here, where it is made): a pull shorter than the load window whose
/// window mean stays compressive is not seen by the check; the glued lap is kept then.
#[derive(Debug, Clone)]
pub struct LumpedUnilateralDriver {
    car: QuarterCar,
    glued: Box<Driver>,
}

impl LumpedUnilateralDriver {
    /// The driver over `glued` (the driver the bilateral contact would use) for `car`; checks
    /// the static load `m g > 0`.
    pub fn new(
        car: &QuarterCar,
        glued: Driver,
        config: &PassageConfig,
    ) -> Result<Self, PassageError> {
        let flat = check_ring(config)?;
        LumpedFlightModel::new(*car, &flat, config.speed, config.gravity)?;
        Ok(Self {
            car: *car,
            glued: Box::new(glued),
        })
    }

    /// The glued (bilateral) driver behind it.
    pub fn glued(&self) -> &Driver {
        &self.glued
    }

    /// The lap `run` asks for on the general path with the flight mode (periodic from a warm
    /// start or the entry state, which is also its rest state, or transient from the entry).
    fn flight_lap(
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
            *lap = self.flight_lap(config, road, Run::Periodic(warm))?;
            return Ok(());
        };
        let glued_warm = converted.as_ref().or(warm);
        self.glued
            .steady_lap_into(config, road, glued_warm, work, lap)?;
        if lap.stats.min_contact_force < 0.0 {
            *lap = self.flight_lap(config, road, Run::Periodic(glued_warm))?;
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
        _work: &mut PassageWork,
        lap: &mut Lap,
    ) -> Result<(), PassageError> {
        check_road(config, road)?;
        *lap = self.flight_lap(config, road, Run::Transient { approach_laps })?;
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
