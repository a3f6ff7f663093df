//! The paper's lumped quarter car (one mass on one suspension element) under unilateral
//! contact: in contact exactly [`QuarterCarModel`]; where the total contact force `N = S − F`
//! falls through zero the suspension's road end (massless) leaves the road, the element is
//! unloaded at its free length `x_free` (`F(x_free) = S`, [`free_length`]) and the mass falls
//! under gravity alone, `ÿ = −g` (in static-equilibrium coordinates `m ÿ = −S`, so the
//! window-mean load from momentum is exactly `F = S`: the road receives nothing). It lands when
//! the end at free length meets the road with the element pressing: `min(x_free − (y − u), N)`
//! rises through zero, `N` the force the element would carry glued (its slip law with
//! `sgn(w)`; see [`super::contact`]).
//!
//! Assumption (stated where it is made): the massless end rests at the free length in flight.
//! With a damper or friction the element releases at `F = S` with `x < x_free`; its end then
//! sits below the free-length position and the landing waits until both the free-length end
//! touches and the glued force would push, so a short dip of `N` below zero is one flight of
//! zero length only when `N` recovers before the end clears the road.

use super::contact::{AxleMode, contact_switch, free_length};
use super::{HybridError, QuarterCarModel, RoadCurvature, positive};
use crate::QuarterCar;
use nalgebra::{SVector, Vector2};
use washboard_integrator::{Direction, PiecewiseSmooth, Transition};

/// The lumped quarter car with a flight mode over `road` at `speed` under `gravity`.
#[derive(Debug, Clone, Copy)]
pub struct LumpedFlightModel<'r, R: ?Sized> {
    inner: QuarterCarModel<'r, R>,
    car: QuarterCar,
    static_load: f64,
    gravity: f64,
    x_free: f64,
}

impl<'r, R: RoadCurvature + ?Sized> LumpedFlightModel<'r, R> {
    /// The model; checks the car as [`QuarterCarModel::new`] and a positive static load `m g`.
    pub fn new(
        car: QuarterCar,
        road: &'r R,
        speed: f64,
        gravity: f64,
    ) -> Result<Self, HybridError> {
        let inner = QuarterCarModel::new(car, road, speed)?;
        let static_load = car.mass * gravity;
        positive("static load m g", static_load)?;
        Ok(Self {
            inner,
            car,
            static_load,
            gravity,
            x_free: free_length(&car.suspension, static_load),
        })
    }

    /// The suspension's free length `x_free` [m] from static equilibrium.
    pub fn free_length(&self) -> f64 {
        self.x_free
    }

    /// The suspension force F [N] (tension positive) in `mode`: `S` in flight.
    pub fn force(&self, mode: &AxleMode, t: f64, y: &Vector2<f64>) -> f64 {
        if mode.flight {
            self.static_load
        } else {
            self.inner.force(mode.suspension, t, y)
        }
    }

    /// The total contact force `S − F` [N] (zero in flight).
    pub fn contact_force(&self, mode: &AxleMode, t: f64, y: &Vector2<f64>) -> f64 {
        self.static_load - self.force(mode, t, y)
    }

    /// `mode` with its contact made consistent with the state (a warm start on a changed road):
    /// a flight whose end at free length is in the road with the element pressing lands, a
    /// contact whose force is negative lifts off.
    pub fn settle_contact(&self, t: f64, y: &Vector2<f64>, mode: AxleMode) -> AxleMode {
        if mode.flight {
            let (delta, n) = self.glued(t, y);
            if delta > 0.0 && n > 0.0 {
                return AxleMode::ground(self.inner.initial_mode(t, y));
            }
            mode
        } else if self.contact_force(&mode, t, y) < 0.0 {
            AxleMode {
                flight: true,
                ..mode
            }
        } else {
            mode
        }
    }

    /// `(x_free − (y − u), N)`: the end's compression [m] and the force [N] the element would
    /// carry glued, with the slip law of `sgn(w)` (spring and damper only at `w = 0`).
    fn glued(&self, t: f64, y: &Vector2<f64>) -> (f64, f64) {
        let (u, ud, _) = self.inner.road_at(t);
        let f = self.car.suspension.slip_force(y[0] - u, y[1] - ud);
        (self.x_free - (y[0] - u), self.static_load - f)
    }
}

impl<R: RoadCurvature + ?Sized> PiecewiseSmooth<2> for LumpedFlightModel<'_, R> {
    type Mode = AxleMode;

    fn num_switching(&self) -> usize {
        2
    }

    fn fastest_rate(&self) -> Option<f64> {
        self.inner.fastest_rate()
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.inner.next_breakpoint(t)
    }

    #[inline]
    fn rhs(&self, mode: &AxleMode, t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        if mode.flight {
            Vector2::new(y[1], -self.gravity)
        } else {
            self.inner.rhs(&mode.suspension, t, y)
        }
    }

    fn switching(&self, mode: &AxleMode, t: f64, y: &SVector<f64, 2>, g: &mut [f64]) {
        if mode.flight {
            g[0] = 0.0;
            let (delta, n) = self.glued(t, y);
            g[1] = contact_switch(true, delta, n);
        } else {
            // (one road lookup for both: the values of `inner.switching` and `contact_force`)
            let (g0, force) = self.inner.switching_and_force(mode.suspension, t, y);
            g[0] = g0;
            g[1] = self.static_load - force;
        }
    }

    fn direction(&self, mode: &AxleMode, i: usize) -> Direction {
        match (i, mode.flight) {
            (0, true) => Direction::Inactive,
            (0, false) => self.inner.direction(&mode.suspension, 0),
            (_, false) => Direction::Falling,
            (_, true) => Direction::Rising,
        }
    }

    fn event(
        &self,
        mode: &AxleMode,
        i: usize,
        t: f64,
        y: &SVector<f64, 2>,
    ) -> Transition<AxleMode, 2> {
        self.events(mode, &[i], t, y)
    }

    /// Lift-off (the element unloads, its mode is kept for the record), landing (the element
    /// takes the mode of `sgn(w)`, or sticks where its friction holds at `w = 0`), and the
    /// suspension's own switches as in [`QuarterCarModel`].
    fn events(
        &self,
        mode: &AxleMode,
        crossed: &[usize],
        t: f64,
        y: &SVector<f64, 2>,
    ) -> Transition<AxleMode, 2> {
        if crossed.contains(&1) {
            if mode.flight {
                let ground = self.inner.initial_mode(t, y);
                return Transition {
                    mode: AxleMode::ground(ground),
                    state: None,
                };
            }
            return Transition {
                mode: AxleMode {
                    suspension: mode.suspension,
                    flight: true,
                },
                state: None,
            };
        }
        let tr = self.inner.event(&mode.suspension, 0, t, y);
        Transition {
            mode: AxleMode::ground(tr.mode),
            state: tr.state,
        }
    }

    fn initial_mode(&self, t: f64, y: &SVector<f64, 2>) -> AxleMode {
        let ground = AxleMode::ground(self.inner.initial_mode(t, y));
        if self.contact_force(&ground, t, y) > 0.0 {
            ground
        } else {
            AxleMode {
                flight: true,
                ..ground
            }
        }
    }
}
