//! The general-path drivers of the wheeled cars, which can leave the road: the two-mass quarter
//! car ([`WheeledQuarterDriver`]) and the wheeled half car ([`WheeledHalfDriver`]), with each
//! wheel's flight statistics ([`WheelContact`]) from the recorded lap's events, and the lap
//! helpers the lumped car's flight mode shares ([`crate::unilateral`]).

use crate::config::PassageConfig;
use crate::driver::{SteadyLapDriver, check_general, check_ring, general_words, stiffness_of};
use crate::error::{PassageError, WarmStartMismatch};
use crate::general::{GeneralLap, general_lap};
use crate::lap::{Lap, LapRequest, LapRun, WheelContact, load_statistics};
use crate::transient::{axle_entry, entry_height};
use crate::warm::WarmStart;
use nalgebra::SVector;
use washboard_integrator::{PiecewiseSmooth, Start};
use washboard_vehicle::hybrid::{
    AxleMode, LumpedFlightModel, WheelMode, WheeledHalfModel, WheeledQuarterModel, count_flights,
    wheeled_half_static_loads,
};
use washboard_vehicle::{ContactLaw, WheeledHalfCar, WheeledQuarterCar};

/// Per wheel, the flight statistics of a recorded lap from its start mode and events.
pub(crate) fn contacts<const W: usize, const N: usize>(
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
pub(crate) fn warm_of<const W: usize, const N: usize>(
    lap: &GeneralLap<[AxleMode; W], N>,
) -> WarmStart {
    WarmStart::general(
        lap.next_state().iter().copied().collect(),
        lap.solution.mode.iter().map(|m| m.suspension).collect(),
        lap.solution.mode.iter().map(|m| m.flight).collect(),
    )
}

/// The recorded lap of a car that can fly: its `loads` [N] and `(dynamic load coefficient,
/// minimum contact force)` ([`unilateral_statistics`]), each wheel's flight statistics
/// ([`contacts`]) and the warm start ([`warm_of`]).
pub(crate) fn flying_lap<const W: usize, const N: usize>(
    lap: &GeneralLap<[AxleMode; W], N>,
    config: &PassageConfig,
    loads: Vec<f64>,
    (dlc, min_contact): (f64, f64),
) -> Lap {
    Lap {
        contact: contacts(lap, config.period()),
        stats: lap.stats(dlc, min_contact),
        loads,
        warm: warm_of(lap),
    }
}

/// [`general_lap`] of a one-wheel model (`model`, as [`OneWheel`]) from `start`, its mode first
/// settled on the road by `settle(y, mode)`, sampled at the wheel's window edges.
pub(crate) fn one_wheel_lap<S, const N: usize>(
    model: &S,
    mut start: Start<[AxleMode; 1], N>,
    settle: impl Fn(&SVector<f64, N>, AxleMode) -> AxleMode,
    config: &PassageConfig,
    run: LapRun<'_>,
) -> Result<GeneralLap<[AxleMode; 1], N>, PassageError>
where
    S: PiecewiseSmooth<N, Mode = [AxleMode; 1]>,
{
    start.mode = start.mode.map(|[m]| [settle(&start.y, m)]);
    let w = config.half_width();
    general_lap(model, start, config, &[(-w, 0.0), (w, 0.0)], run)
}

/// A general start from `warm` (checked against `len` states and `W` wheels), or `rest`.
pub(crate) fn start_of<const W: usize, const N: usize>(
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
        Some(WarmStart::Exact { .. }) => Err(PassageError::WarmStart(WarmStartMismatch::ExactPath)),
    }
}

/// The mode of a one-wheel model as the one-wheel array the lap helpers take.
#[derive(Debug, Clone, Copy)]
pub(crate) struct OneWheel<'m, S>(pub(crate) &'m S);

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
pub(crate) fn quarter_loads<const N: usize>(
    lap: &GeneralLap<[AxleMode; 1], N>,
    config: &PassageConfig,
    p: impl Fn(&SVector<f64, N>) -> f64,
) -> Vec<f64> {
    let change = p(&lap.solution.y) - p(&lap.start.y);
    lap.window_means(0, config, p, change, -1.0)
}

/// [`load_statistics`] of a lap that can fly: the minimum contact force is the total force
/// (zero in flight, never below). A window wholly in flight has the total force `S − S` up to
/// a few roundings of S (its load from momentum), so values within 1e-9 S below zero are the
/// zero of flight and are reported as 0; a larger negative value (a pull, which the flight
/// modes exclude) is kept as is, so a fault stays visible.
pub(crate) fn unilateral_statistics(wheels: &[(&[f64], f64)]) -> (f64, f64) {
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

impl SteadyLapDriver for WheeledQuarterDriver {
    /// The lap `run` asks for (periodic from a warm start or the entry state, which is also
    /// its rest state, or transient from the entry).
    fn lap_into(&self, request: LapRequest<'_>, out: &mut Lap) -> Result<(), PassageError> {
        let (config, road, run) = (request.config, request.road, request.run);
        let model =
            WheeledQuarterModel::new(self.car, road, config.speed, config.gravity, self.contact)?;
        let u0 = entry_height(road);
        let rest = SVector::<f64, 4>::from([u0, 0.0, u0, 0.0]);
        let start = start_of::<1, 4>(run.warm(), rest)?;
        let settle = |y: &SVector<f64, 4>, m| model.settle_contact(0.0, y, m);
        let lap = one_wheel_lap(&OneWheel(&model), start, settle, config, run)?;
        let (ms, mu) = (self.car.body.mass, self.car.wheel.mass);
        let loads = quarter_loads(&lap, config, |y| ms * y[1] + mu * y[3]);
        let (dlc, min_contact) = unilateral_statistics(&[(&loads, model.static_load())]);
        *out = flying_lap(&lap, config, loads, (dlc, min_contact));
        Ok(())
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        vec![self.car.total_mass() * gravity]
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), WarmStartMismatch> {
        check_general(warm, 4, 1)
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        general_words(config)
    }
    fn check_stiffness(&self, config: &PassageConfig) -> Result<(), PassageError> {
        let flat = check_ring(config)?;
        let model =
            WheeledQuarterModel::new(self.car, &flat, config.speed, config.gravity, self.contact)?;
        stiffness_of(&model, config)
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

impl SteadyLapDriver for WheeledHalfDriver {
    /// The lap `run` asks for (periodic from a warm start or the entry state, which is also
    /// its rest state, or transient from the entry).
    fn lap_into(&self, request: LapRequest<'_>, out: &mut Lap) -> Result<(), PassageError> {
        let (config, road, run) = (request.config, request.road, request.run);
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
        let l = sf + sr;
        let (m, j) = (car.body.mass, car.body.inertia);
        let (muf, mur) = (car.front_wheel.mass, car.rear_wheel.mass);
        // each tyre's force is −dq/dt of q_f = (m s_r ż + J θ̇)/L + m_uf ẏ_uf and
        // q_r = (m s_f ż − J θ̇)/L + m_ur ẏ_ur (the module docs of the model)
        let qf = |y: &SVector<f64, 8>| (m * sr * y[1] + j * y[3]) / l + muf * y[5];
        let qr = |y: &SVector<f64, 8>| (m * sf * y[1] - j * y[3]) / l + mur * y[7];
        let means = |k: usize, q: &dyn Fn(&SVector<f64, 8>) -> f64| {
            lap.window_means(k, config, q, q(&lap.solution.y) - q(&lap.start.y), -1.0)
        };
        let front = means(0, &qf);
        let rear = means(2, &qr);
        let [s_f, s_r] = model.static_loads();
        let (dlc, min_contact) = unilateral_statistics(&[(&front, s_f), (&rear, s_r)]);
        let loads = front.iter().zip(&rear).map(|(a, b)| a + b).collect();
        *out = flying_lap(&lap, config, loads, (dlc, min_contact));
        Ok(())
    }

    fn static_loads(&self, gravity: f64) -> Vec<f64> {
        wheeled_half_static_loads(&self.car, gravity).to_vec()
    }

    fn accepts(&self, warm: &WarmStart) -> Result<(), WarmStartMismatch> {
        check_general(warm, 8, 2)
    }

    fn describe(&self, config: &PassageConfig) -> &'static str {
        general_words(config)
    }
    fn check_stiffness(&self, config: &PassageConfig) -> Result<(), PassageError> {
        let flat = check_ring(config)?;
        let model =
            WheeledHalfModel::new(self.car, &flat, config.speed, config.gravity, self.contact)?;
        stiffness_of(&model, config)
    }
}
