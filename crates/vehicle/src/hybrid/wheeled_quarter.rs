//! The two-mass quarter car (body, suspension, wheel, tyre) as a piecewise-smooth system, with
//! the suspension's slip/stick modes and the tyre's contact/flight (see [`super::contact`]).
//!
//! State `(y_s, ẏ_s, y_u, ẏ_u)` [m, m/s] from static equilibrium, positive up. Suspension
//! `F(x, w)`, `x = y_s − y_u`, `w = ẏ_s − ẏ_u`; tyre dynamic force `F_t = c_t (y_u − u) +
//! d_t (ẏ_u − u̇)` in contact and `F_t = S_w` in flight (the total tyre force is zero);
//! `m_s ÿ_s = −F`, `m_u ÿ_u = F − F_t`. While the suspension sticks (`w = 0`) both masses move
//! together: `F = F_t m_s / (m_s + m_u)` from both equations, and the friction needed to hold is
//! `f = F − c x − c₃ x³`. The total momentum `P = m_s ẏ_s + m_u ẏ_u` has `Ṗ = −F_t` in every
//! mode, so the window-mean tyre force is `−ΔP/Δt` exactly, flights included.

use super::contact::{AxleMode, contact_switch};
use super::{
    HybridError, RoadCurvature, WheelMode, check_suspension, max_damping, next_knot_time,
    next_mode, positive,
};
use crate::{ContactLaw, Suspension, WheeledQuarterCar};
use nalgebra::{Matrix4, SVector, Vector4};
use washboard_integrator::{Direction, PiecewiseSmooth, Transition};

/// The two-mass quarter car over `road` at `speed` [m/s] under `gravity` [m/s²] and `contact`.
#[derive(Debug, Clone, Copy)]
pub struct WheeledQuarterModel<'r, R: ?Sized> {
    car: WheeledQuarterCar,
    road: &'r R,
    speed: f64,
    contact: ContactLaw,
    /// Static tyre load `S_w = (m_s + m_u) g` [N].
    static_load: f64,
}

/// Checks a wheel: mass and tyre stiffness positive, tyre damping non-negative, all finite.
pub(super) fn check_wheel(w: &crate::Wheel) -> Result<(), HybridError> {
    positive("wheel mass", w.mass)?;
    positive("tyre stiffness", w.tyre.stiffness)?;
    if !(w.tyre.damping.is_finite() && w.tyre.damping >= 0.0) {
        return Err(HybridError::InvalidParameter {
            name: "tyre damping",
            value: w.tyre.damping,
            requirement: "non-negative and finite",
        });
    }
    Ok(())
}

impl<'r, R: RoadCurvature + ?Sized> WheeledQuarterModel<'r, R> {
    /// The model; checks the parameters (masses, stiffnesses > 0, dampings ≥ 0, |ζ| ≤ 1, a
    /// positive static load under unilateral contact).
    pub fn new(
        car: WheeledQuarterCar,
        road: &'r R,
        speed: f64,
        gravity: f64,
        contact: ContactLaw,
    ) -> Result<Self, HybridError> {
        positive("mass", car.body.mass)?;
        check_suspension(&car.body.suspension, "suspension")?;
        check_wheel(&car.wheel)?;
        if !speed.is_finite() {
            return Err(HybridError::InvalidParameter {
                name: "speed",
                value: speed,
                requirement: "finite",
            });
        }
        let static_load = car.total_mass() * gravity;
        if contact == ContactLaw::Unilateral {
            positive("static wheel load (m_s + m_u) g", static_load)?;
        }
        Ok(Self {
            car,
            road,
            speed,
            contact,
            static_load,
        })
    }

    /// The static tyre load `S_w` [N].
    pub fn static_load(&self) -> f64 {
        self.static_load
    }

    #[inline]
    fn road_at(&self, t: f64) -> (f64, f64) {
        let (u, slope) = self.road.elevation_and_slope(self.speed * t);
        (u, self.speed * slope)
    }

    #[inline]
    fn susp(&self) -> &Suspension {
        &self.car.body.suspension
    }

    /// Tyre compression δ [m] and the force `N = c_t δ + d_t δ̇` [N] it would carry (as if in
    /// contact) at `(t, y)`.
    #[inline]
    pub fn tyre(&self, t: f64, y: &Vector4<f64>) -> (f64, f64) {
        let (u, ud) = self.road_at(t);
        let tyre = &self.car.wheel.tyre;
        let delta = self.static_load / tyre.stiffness - (y[2] - u);
        let rate = -(y[3] - ud);
        (delta, tyre.stiffness * delta + tyre.damping * rate)
    }

    /// The dynamic tyre force `F_t` [N] (tension positive; `S_w` in flight).
    #[inline]
    pub fn tyre_force(&self, mode: &AxleMode, t: f64, y: &Vector4<f64>) -> f64 {
        if mode.flight {
            return self.static_load;
        }
        let (_, n) = self.tyre(t, y);
        self.static_load - n
    }

    /// Suspension force `F` [N] (tension positive) in `mode` at `(t, y)`.
    #[inline]
    pub fn suspension_force(&self, mode: &AxleMode, t: f64, y: &Vector4<f64>) -> f64 {
        match mode.suspension {
            WheelMode::Stick => {
                let (ms, mu) = (self.car.body.mass, self.car.wheel.mass);
                self.tyre_force(mode, t, y) * ms / (ms + mu)
            }
            m => self.susp().mode_force(m, y[0] - y[2], y[1] - y[3]),
        }
    }

    /// Friction force [N] needed to hold `w = 0` with the contact of `mode`.
    #[inline]
    fn needed_friction(&self, mode: &AxleMode, t: f64, y: &Vector4<f64>) -> f64 {
        let stick = AxleMode {
            suspension: WheelMode::Stick,
            ..*mode
        };
        self.suspension_force(&stick, t, y) - self.susp().spring_force(y[0] - y[2])
    }

    /// `mode` with its contact made consistent with the state (a warm start on a changed road
    /// may find the wheel below the road in flight, or pulled on it): in contact iff `δ > 0`
    /// and `N > 0` (always under bilateral contact).
    pub fn settle_contact(&self, t: f64, y: &Vector4<f64>, mode: AxleMode) -> AxleMode {
        let (delta, n) = self.tyre(t, y);
        AxleMode {
            flight: self.contact == ContactLaw::Unilateral && !(delta > 0.0 && n > 0.0),
            ..mode
        }
    }

    /// The total contact force `S_w − F_t` [N] (zero in flight).
    pub fn contact_force(&self, mode: &AxleMode, t: f64, y: &Vector4<f64>) -> f64 {
        self.static_load - self.tyre_force(mode, t, y)
    }
}

impl<R: RoadCurvature + ?Sized> PiecewiseSmooth<4> for WheeledQuarterModel<'_, R> {
    type Mode = AxleMode;

    fn num_switching(&self) -> usize {
        2
    }

    /// The largest eigenvalue modulus of the linearised car in contact (stiffer damping branch;
    /// the cubic term's stiffening is not included).
    fn fastest_rate(&self) -> Option<f64> {
        let s = self.susp();
        let (ms, mu) = (self.car.body.mass, self.car.wheel.mass);
        let (k, d) = (s.stiffness, max_damping(s));
        let (kt, dt) = (self.car.wheel.tyre.stiffness, self.car.wheel.tyre.damping);
        #[rustfmt::skip]
        let m = Matrix4::new(
            0.0, 1.0, 0.0, 0.0,
            -k / ms, -d / ms, k / ms, d / ms,
            0.0, 0.0, 0.0, 1.0,
            k / mu, d / mu, -(k + kt) / mu, -(d + dt) / mu,
        );
        super::fastest_mode(&m)
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        next_knot_time(self.road, self.speed, 0.0, t)
    }

    #[inline]
    fn rhs(&self, mode: &AxleMode, t: f64, y: &SVector<f64, 4>) -> SVector<f64, 4> {
        let ft = self.tyre_force(mode, t, y);
        let f = self.suspension_force(mode, t, y);
        Vector4::new(
            y[1],
            -f / self.car.body.mass,
            y[3],
            (f - ft) / self.car.wheel.mass,
        )
    }

    fn switching(&self, mode: &AxleMode, t: f64, y: &SVector<f64, 4>, g: &mut [f64]) {
        g[0] = match mode.suspension {
            WheelMode::Stick => self.needed_friction(mode, t, y).abs() - self.susp().friction,
            _ => y[1] - y[3],
        };
        let (delta, n) = self.tyre(t, y);
        g[1] = contact_switch(mode.flight, delta, n);
    }

    fn direction(&self, mode: &AxleMode, i: usize) -> Direction {
        if i == 1 {
            return match (self.contact, mode.flight) {
                (ContactLaw::Bilateral, _) => Direction::Inactive,
                (_, false) => Direction::Falling,
                (_, true) => Direction::Rising,
            };
        }
        super::suspension_direction(self.susp(), mode.suspension)
    }

    fn event(
        &self,
        mode: &AxleMode,
        i: usize,
        t: f64,
        y: &SVector<f64, 4>,
    ) -> Transition<AxleMode, 4> {
        self.events(mode, &[i], t, y)
    }

    /// The contact changes first (lift-off or landing), then the suspension decides its mode
    /// with the new contact (the holding force depends on the tyre force); a sticking element
    /// that the new contact asks more than `R` of slips.
    fn events(
        &self,
        mode: &AxleMode,
        crossed: &[usize],
        t: f64,
        y: &SVector<f64, 4>,
    ) -> Transition<AxleMode, 4> {
        let mut new = *mode;
        if crossed.contains(&1) {
            new.flight = !mode.flight;
        }
        let s = self.susp();
        let mut state = None;
        if crossed.contains(&0) {
            let f = self.needed_friction(&new, t, y);
            new.suspension = next_mode(s, mode.suspension, f);
            if new.suspension == WheelMode::Stick {
                // w = 0 exactly at the stick (a jump of the order of the root bracket): both
                // masses take the momentum-weighted common velocity
                let (ms, mu) = (self.car.body.mass, self.car.wheel.mass);
                let v = (ms * y[1] + mu * y[3]) / (ms + mu);
                state = Some(Vector4::new(y[0], v, y[2], v));
            }
        } else if new.suspension == WheelMode::Stick {
            let f = self.needed_friction(&new, t, y);
            if f.abs() > s.friction {
                new.suspension = if f > 0.0 {
                    WheelMode::SlipPositive
                } else {
                    WheelMode::SlipNegative
                };
            }
        }
        Transition { mode: new, state }
    }

    fn initial_mode(&self, t: f64, y: &SVector<f64, 4>) -> AxleMode {
        let (delta, n) = self.tyre(t, y);
        let flight = self.contact == ContactLaw::Unilateral && !(delta > 0.0 && n > 0.0);
        let mut mode = AxleMode {
            suspension: WheelMode::SlipPositive,
            flight,
        };
        let w = y[1] - y[3];
        mode.suspension = if w > 0.0 {
            WheelMode::SlipPositive
        } else if w < 0.0 {
            WheelMode::SlipNegative
        } else {
            let f = self.needed_friction(&mode, t, y);
            WheelMode::SlipPositive.min_stick(self.susp(), f)
        };
        mode
    }
}
